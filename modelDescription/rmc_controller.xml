<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="rmc_controller_panda" guid="{f8e3cffe-3280-9790-ada7-0208bf22d3b1}" description="rmc controller for the arm `panda` (7 joints): every rmc control law (parameter `controller`, default computed-torque) at T_c, tau direct feedthrough of the measured state and the reference" generationTool="rmc 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="rmc_controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="1/(rad.s2)">
      <BaseUnit s="-2" rad="-1"/>
    </Unit>
    <Unit name="1/J">
      <BaseUnit kg="-1" m="-2" s="2"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m/(rad.s)">
      <BaseUnit kg="1" m="2" s="-3" rad="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m">
      <BaseUnit kg="1" m="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </SimpleType>
    <SimpleType name="AngularAcceleration">
      <Real quantity="AngularAcceleration" unit="rad/s2" displayUnit="deg/s2"/>
    </SimpleType>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s"/>
    </SimpleType>
    <SimpleType name="Acceleration">
      <Real quantity="Acceleration" unit="m/s2"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="Mass">
      <Real quantity="Mass" unit="kg"/>
    </SimpleType>
    <SimpleType name="Frequency">
      <Real quantity="Frequency" unit="Hz"/>
    </SimpleType>
    <SimpleType name="rmc.Controller" description="the control laws of rmc (CLI names)">
      <Enumeration>
        <Item name="pd-gravity" value="1"/>
        <Item name="computed-torque" value="2"/>
        <Item name="pid" value="3"/>
        <Item name="pid-cascade" value="4"/>
        <Item name="partial-computed-torque" value="5"/>
        <Item name="feedforward-computed-torque" value="6"/>
        <Item name="task-space-pd" value="7"/>
        <Item name="task-space-id" value="8"/>
        <Item name="sliding-mode" value="9"/>
        <Item name="adaptive" value="10"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="rmc.TrajectorySource" description="where the reference comes from">
      <Enumeration>
        <Item name="external" value="1"/>
        <Item name="quintic" value="2"/>
        <Item name="sine" value="3"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="rmc.velocity_estimator" description="velocity the laws use: &quot;measured&quot; q̇ (default), &quot;differentiator&quot; (low-passed backward difference of q) or &quot;observer&quot; (Luenberger observer on the model)">
      <Enumeration>
        <Item name="measured" value="1"/>
        <Item name="differentiator" value="2"/>
        <Item name="observer" value="3"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="rmc.friction_velocity" description="v of the friction feedforward: &quot;reference&quot; q̇_d (default) or &quot;measured&quot; (the velocity the law uses)">
      <Enumeration>
        <Item name="reference" value="1"/>
        <Item name="measured" value="2"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="rmc.anti_windup" description="anti-windup of the integral under the torque limit (default back-calculation)">
      <Enumeration>
        <Item name="back-calculation" value="1"/>
        <Item name="clamping" value="2"/>
        <Item name="conditional" value="3"/>
        <Item name="none" value="4"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="rmc.structure" description="loops: pi, p-pi (default), p-p-pi, pi-pi-pi (Siciliano §8.3.1)">
      <Enumeration>
        <Item name="pi" value="1"/>
        <Item name="p-pi" value="2"/>
        <Item name="p-p-pi" value="3"/>
        <Item name="pi-pi-pi" value="4"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="rmc.P" description="P of H̃ᵀQ + QH̃ = −P: &quot;scaled&quot; = blockdiag(K_P, I) (default), &quot;identity&quot;">
      <Enumeration>
        <Item name="scaled" value="1"/>
        <Item name="identity" value="2"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="lifecycle: instantiation, initialization, reset, state save and restore"/>
    <Category name="logStatusWarning" description="calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="calls that returned fmi2Discard (a non-finite input, a plant state leaving its limits)"/>
    <Category name="logStatusError" description="calls that returned fmi2Error (illegal call sequence, unknown value reference, bad value)"/>
    <Category name="logStatusFatal" description="calls that returned fmi2Fatal"/>
    <Category name="logAll" description="every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="3.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="q[1]" valueReference="0" description="measured position of joint 1 (panda_joint1)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="q[2]" valueReference="1" description="measured position of joint 2 (panda_joint2)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="q[3]" valueReference="2" description="measured position of joint 3 (panda_joint3)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="q[4]" valueReference="3" description="measured position of joint 4 (panda_joint4)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="-0.2199"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="q[5]" valueReference="4" description="measured position of joint 5 (panda_joint5)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="q[6]" valueReference="5" description="measured position of joint 6 (panda_joint6)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.17099999999999999"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="q[7]" valueReference="6" description="measured position of joint 7 (panda_joint7)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="qd[1]" valueReference="7" description="measured velocity of joint 1 (panda_joint1)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="qd[2]" valueReference="8" description="measured velocity of joint 2 (panda_joint2)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="qd[3]" valueReference="9" description="measured velocity of joint 3 (panda_joint3)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="qd[4]" valueReference="10" description="measured velocity of joint 4 (panda_joint4)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="qd[5]" valueReference="11" description="measured velocity of joint 5 (panda_joint5)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="qd[6]" valueReference="12" description="measured velocity of joint 6 (panda_joint6)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="qd[7]" valueReference="13" description="measured velocity of joint 7 (panda_joint7)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="q_ref[1]" valueReference="14" description="reference position (trajectory.source = external) of joint 1 (panda_joint1)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="q_ref[2]" valueReference="15" description="reference position (trajectory.source = external) of joint 2 (panda_joint2)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="q_ref[3]" valueReference="16" description="reference position (trajectory.source = external) of joint 3 (panda_joint3)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="q_ref[4]" valueReference="17" description="reference position (trajectory.source = external) of joint 4 (panda_joint4)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="-0.2199"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="q_ref[5]" valueReference="18" description="reference position (trajectory.source = external) of joint 5 (panda_joint5)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="q_ref[6]" valueReference="19" description="reference position (trajectory.source = external) of joint 6 (panda_joint6)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.17099999999999999"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="q_ref[7]" valueReference="20" description="reference position (trajectory.source = external) of joint 7 (panda_joint7)" causality="input" variability="continuous">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="qd_ref[1]" valueReference="21" description="reference velocity (trajectory.source = external) of joint 1 (panda_joint1)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="qd_ref[2]" valueReference="22" description="reference velocity (trajectory.source = external) of joint 2 (panda_joint2)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="qd_ref[3]" valueReference="23" description="reference velocity (trajectory.source = external) of joint 3 (panda_joint3)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="qd_ref[4]" valueReference="24" description="reference velocity (trajectory.source = external) of joint 4 (panda_joint4)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="qd_ref[5]" valueReference="25" description="reference velocity (trajectory.source = external) of joint 5 (panda_joint5)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="qd_ref[6]" valueReference="26" description="reference velocity (trajectory.source = external) of joint 6 (panda_joint6)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="qd_ref[7]" valueReference="27" description="reference velocity (trajectory.source = external) of joint 7 (panda_joint7)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="qdd_ref[1]" valueReference="28" description="reference acceleration (trajectory.source = external) of joint 1 (panda_joint1)" causality="input" variability="continuous">
      <Real declaredType="AngularAcceleration" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="qdd_ref[2]" valueReference="29" description="reference acceleration (trajectory.source = external) of joint 2 (panda_joint2)" causality="input" variability="continuous">
      <Real declaredType="AngularAcceleration" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="qdd_ref[3]" valueReference="30" description="reference acceleration (trajectory.source = external) of joint 3 (panda_joint3)" causality="input" variability="continuous">
      <Real declaredType="AngularAcceleration" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="qdd_ref[4]" valueReference="31" description="reference acceleration (trajectory.source = external) of joint 4 (panda_joint4)" causality="input" variability="continuous">
      <Real declaredType="AngularAcceleration" start="0.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="qdd_ref[5]" valueReference="32" description="reference acceleration (trajectory.source = external) of joint 5 (panda_joint5)" causality="input" variability="continuous">
      <Real declaredType="AngularAcceleration" start="0.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="qdd_ref[6]" valueReference="33" description="reference acceleration (trajectory.source = external) of joint 6 (panda_joint6)" causality="input" variability="continuous">
      <Real declaredType="AngularAcceleration" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="qdd_ref[7]" valueReference="34" description="reference acceleration (trajectory.source = external) of joint 7 (panda_joint7)" causality="input" variability="continuous">
      <Real declaredType="AngularAcceleration" start="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="x_ref[1]" valueReference="35" description="task reference position x of the tip frame `panda_link7` in the world frame (used by the task-space laws when use_x_ref = true and trajectory.source = external)" causality="input" variability="continuous">
      <Real declaredType="Length" start="0.1736441685443647"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="x_ref[2]" valueReference="36" description="task reference position y of the tip frame `panda_link7` in the world frame (used by the task-space laws when use_x_ref = true and trajectory.source = external)" causality="input" variability="continuous">
      <Real declaredType="Length" start="4.436124200430348e-18"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="x_ref[3]" valueReference="37" description="task reference position z of the tip frame `panda_link7` in the world frame (used by the task-space laws when use_x_ref = true and trajectory.source = external)" causality="input" variability="continuous">
      <Real declaredType="Length" start="1.0374474061177303"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="xd_ref[1]" valueReference="38" description="task reference velocity x of the tip frame `panda_link7` in the world frame (used by the task-space laws when use_x_ref = true and trajectory.source = external)" causality="input" variability="continuous">
      <Real declaredType="Velocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="xd_ref[2]" valueReference="39" description="task reference velocity y of the tip frame `panda_link7` in the world frame (used by the task-space laws when use_x_ref = true and trajectory.source = external)" causality="input" variability="continuous">
      <Real declaredType="Velocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="xd_ref[3]" valueReference="40" description="task reference velocity z of the tip frame `panda_link7` in the world frame (used by the task-space laws when use_x_ref = true and trajectory.source = external)" causality="input" variability="continuous">
      <Real declaredType="Velocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="xdd_ref[1]" valueReference="41" description="task reference acceleration x of the tip frame `panda_link7` in the world frame (used by the task-space laws when use_x_ref = true and trajectory.source = external)" causality="input" variability="continuous">
      <Real declaredType="Acceleration" start="0.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="xdd_ref[2]" valueReference="42" description="task reference acceleration y of the tip frame `panda_link7` in the world frame (used by the task-space laws when use_x_ref = true and trajectory.source = external)" causality="input" variability="continuous">
      <Real declaredType="Acceleration" start="0.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="xdd_ref[3]" valueReference="43" description="task reference acceleration z of the tip frame `panda_link7` in the world frame (used by the task-space laws when use_x_ref = true and trajectory.source = external)" causality="input" variability="continuous">
      <Real declaredType="Acceleration" start="0.0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="tau[1]" valueReference="44" description="command of joint 1 (panda_joint1) after the limits; direct feedthrough: computed from the current inputs" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="tau[2]" valueReference="45" description="command of joint 2 (panda_joint2) after the limits; direct feedthrough: computed from the current inputs" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="tau[3]" valueReference="46" description="command of joint 3 (panda_joint3) after the limits; direct feedthrough: computed from the current inputs" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="tau[4]" valueReference="47" description="command of joint 4 (panda_joint4) after the limits; direct feedthrough: computed from the current inputs" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="tau[5]" valueReference="48" description="command of joint 5 (panda_joint5) after the limits; direct feedthrough: computed from the current inputs" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="tau[6]" valueReference="49" description="command of joint 6 (panda_joint6) after the limits; direct feedthrough: computed from the current inputs" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="tau[7]" valueReference="50" description="command of joint 7 (panda_joint7) after the limits; direct feedthrough: computed from the current inputs" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="e_norm" valueReference="51" description="norm of the tracking error (rad/m for joint-space laws, m for task-space laws)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="V" valueReference="52" description="Lyapunov function value where the law&apos;s theory gives one (its unit depends on the law); NaN elsewhere" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="saturated" valueReference="53" description="number of joints whose command the torque limit clipped (0: none)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="pi_hat[1]" valueReference="54" description="adaptive law&apos;s estimate of body1.m; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="pi_hat[2]" valueReference="55" description="adaptive law&apos;s estimate of body1.h_x; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="pi_hat[3]" valueReference="56" description="adaptive law&apos;s estimate of body1.h_y; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="pi_hat[4]" valueReference="57" description="adaptive law&apos;s estimate of body1.h_z; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="pi_hat[5]" valueReference="58" description="adaptive law&apos;s estimate of body1.I_xx; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="pi_hat[6]" valueReference="59" description="adaptive law&apos;s estimate of body1.I_xy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="pi_hat[7]" valueReference="60" description="adaptive law&apos;s estimate of body1.I_yy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="pi_hat[8]" valueReference="61" description="adaptive law&apos;s estimate of body1.I_xz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="pi_hat[9]" valueReference="62" description="adaptive law&apos;s estimate of body1.I_yz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="pi_hat[10]" valueReference="63" description="adaptive law&apos;s estimate of body1.I_zz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="pi_hat[11]" valueReference="64" description="adaptive law&apos;s estimate of body2.m; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="pi_hat[12]" valueReference="65" description="adaptive law&apos;s estimate of body2.h_x; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="pi_hat[13]" valueReference="66" description="adaptive law&apos;s estimate of body2.h_y; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="pi_hat[14]" valueReference="67" description="adaptive law&apos;s estimate of body2.h_z; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="pi_hat[15]" valueReference="68" description="adaptive law&apos;s estimate of body2.I_xx; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="pi_hat[16]" valueReference="69" description="adaptive law&apos;s estimate of body2.I_xy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="pi_hat[17]" valueReference="70" description="adaptive law&apos;s estimate of body2.I_yy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="pi_hat[18]" valueReference="71" description="adaptive law&apos;s estimate of body2.I_xz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="pi_hat[19]" valueReference="72" description="adaptive law&apos;s estimate of body2.I_yz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="pi_hat[20]" valueReference="73" description="adaptive law&apos;s estimate of body2.I_zz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="pi_hat[21]" valueReference="74" description="adaptive law&apos;s estimate of body3.m; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="pi_hat[22]" valueReference="75" description="adaptive law&apos;s estimate of body3.h_x; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="pi_hat[23]" valueReference="76" description="adaptive law&apos;s estimate of body3.h_y; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="pi_hat[24]" valueReference="77" description="adaptive law&apos;s estimate of body3.h_z; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="pi_hat[25]" valueReference="78" description="adaptive law&apos;s estimate of body3.I_xx; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="pi_hat[26]" valueReference="79" description="adaptive law&apos;s estimate of body3.I_xy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="pi_hat[27]" valueReference="80" description="adaptive law&apos;s estimate of body3.I_yy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="pi_hat[28]" valueReference="81" description="adaptive law&apos;s estimate of body3.I_xz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="pi_hat[29]" valueReference="82" description="adaptive law&apos;s estimate of body3.I_yz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="pi_hat[30]" valueReference="83" description="adaptive law&apos;s estimate of body3.I_zz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="pi_hat[31]" valueReference="84" description="adaptive law&apos;s estimate of body4.m; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="pi_hat[32]" valueReference="85" description="adaptive law&apos;s estimate of body4.h_x; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="pi_hat[33]" valueReference="86" description="adaptive law&apos;s estimate of body4.h_y; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="pi_hat[34]" valueReference="87" description="adaptive law&apos;s estimate of body4.h_z; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="pi_hat[35]" valueReference="88" description="adaptive law&apos;s estimate of body4.I_xx; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="pi_hat[36]" valueReference="89" description="adaptive law&apos;s estimate of body4.I_xy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="pi_hat[37]" valueReference="90" description="adaptive law&apos;s estimate of body4.I_yy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="pi_hat[38]" valueReference="91" description="adaptive law&apos;s estimate of body4.I_xz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="pi_hat[39]" valueReference="92" description="adaptive law&apos;s estimate of body4.I_yz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="pi_hat[40]" valueReference="93" description="adaptive law&apos;s estimate of body4.I_zz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="pi_hat[41]" valueReference="94" description="adaptive law&apos;s estimate of body5.m; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="pi_hat[42]" valueReference="95" description="adaptive law&apos;s estimate of body5.h_x; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="pi_hat[43]" valueReference="96" description="adaptive law&apos;s estimate of body5.h_y; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="pi_hat[44]" valueReference="97" description="adaptive law&apos;s estimate of body5.h_z; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="pi_hat[45]" valueReference="98" description="adaptive law&apos;s estimate of body5.I_xx; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="pi_hat[46]" valueReference="99" description="adaptive law&apos;s estimate of body5.I_xy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="pi_hat[47]" valueReference="100" description="adaptive law&apos;s estimate of body5.I_yy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="pi_hat[48]" valueReference="101" description="adaptive law&apos;s estimate of body5.I_xz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="pi_hat[49]" valueReference="102" description="adaptive law&apos;s estimate of body5.I_yz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="pi_hat[50]" valueReference="103" description="adaptive law&apos;s estimate of body5.I_zz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="pi_hat[51]" valueReference="104" description="adaptive law&apos;s estimate of body6.m; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="pi_hat[52]" valueReference="105" description="adaptive law&apos;s estimate of body6.h_x; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="pi_hat[53]" valueReference="106" description="adaptive law&apos;s estimate of body6.h_y; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="pi_hat[54]" valueReference="107" description="adaptive law&apos;s estimate of body6.h_z; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="pi_hat[55]" valueReference="108" description="adaptive law&apos;s estimate of body6.I_xx; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="pi_hat[56]" valueReference="109" description="adaptive law&apos;s estimate of body6.I_xy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="pi_hat[57]" valueReference="110" description="adaptive law&apos;s estimate of body6.I_yy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="pi_hat[58]" valueReference="111" description="adaptive law&apos;s estimate of body6.I_xz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="pi_hat[59]" valueReference="112" description="adaptive law&apos;s estimate of body6.I_yz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="pi_hat[60]" valueReference="113" description="adaptive law&apos;s estimate of body6.I_zz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="pi_hat[61]" valueReference="114" description="adaptive law&apos;s estimate of body7.m; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="pi_hat[62]" valueReference="115" description="adaptive law&apos;s estimate of body7.h_x; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="pi_hat[63]" valueReference="116" description="adaptive law&apos;s estimate of body7.h_y; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="pi_hat[64]" valueReference="117" description="adaptive law&apos;s estimate of body7.h_z; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="pi_hat[65]" valueReference="118" description="adaptive law&apos;s estimate of body7.I_xx; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="pi_hat[66]" valueReference="119" description="adaptive law&apos;s estimate of body7.I_xy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="pi_hat[67]" valueReference="120" description="adaptive law&apos;s estimate of body7.I_yy; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="pi_hat[68]" valueReference="121" description="adaptive law&apos;s estimate of body7.I_xz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="pi_hat[69]" valueReference="122" description="adaptive law&apos;s estimate of body7.I_yz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="pi_hat[70]" valueReference="123" description="adaptive law&apos;s estimate of body7.I_zz; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="pi_hat[71]" valueReference="124" description="adaptive law&apos;s estimate of joint1.F_v; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="pi_hat[72]" valueReference="125" description="adaptive law&apos;s estimate of joint2.F_v; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="pi_hat[73]" valueReference="126" description="adaptive law&apos;s estimate of joint3.F_v; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="pi_hat[74]" valueReference="127" description="adaptive law&apos;s estimate of joint4.F_v; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="pi_hat[75]" valueReference="128" description="adaptive law&apos;s estimate of joint5.F_v; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="pi_hat[76]" valueReference="129" description="adaptive law&apos;s estimate of joint6.F_v; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="pi_hat[77]" valueReference="130" description="adaptive law&apos;s estimate of joint7.F_v; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="pi_hat[78]" valueReference="131" description="adaptive law&apos;s estimate of joint1.F_c; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="pi_hat[79]" valueReference="132" description="adaptive law&apos;s estimate of joint2.F_c; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="pi_hat[80]" valueReference="133" description="adaptive law&apos;s estimate of joint3.F_c; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="pi_hat[81]" valueReference="134" description="adaptive law&apos;s estimate of joint4.F_c; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="pi_hat[82]" valueReference="135" description="adaptive law&apos;s estimate of joint5.F_c; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="pi_hat[83]" valueReference="136" description="adaptive law&apos;s estimate of joint6.F_c; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="pi_hat[84]" valueReference="137" description="adaptive law&apos;s estimate of joint7.F_c; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="pi_hat[85]" valueReference="138" description="adaptive law&apos;s estimate of joint1.armature; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="pi_hat[86]" valueReference="139" description="adaptive law&apos;s estimate of joint2.armature; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="pi_hat[87]" valueReference="140" description="adaptive law&apos;s estimate of joint3.armature; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="pi_hat[88]" valueReference="141" description="adaptive law&apos;s estimate of joint4.armature; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="pi_hat[89]" valueReference="142" description="adaptive law&apos;s estimate of joint5.armature; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="pi_hat[90]" valueReference="143" description="adaptive law&apos;s estimate of joint6.armature; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="pi_hat[91]" valueReference="144" description="adaptive law&apos;s estimate of joint7.armature; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="controller" valueReference="145" description="control law (set with fmi2SetInteger before initialization)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rmc.Controller" start="2"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="T_c" valueReference="146" description="control period: the law runs on the grid t0 + k T_c inside each communication step (zero-order hold)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" min="0.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="model_error" valueReference="147" description="relative error of every inertial parameter of the controller&apos;s model (0.2: 20 % heavier); &gt; -1" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="payload_estimate" valueReference="148" description="payload mass the controller&apos;s model assumes at the tip link&apos;s origin" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Mass" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable name="use_x_ref" valueReference="149" description="task-space laws track the x_ref, xd_ref, xdd_ref inputs (true) or the forward kinematics of the joint reference (false)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable name="trajectory.source" valueReference="150" description="reference: external (the q_ref, qd_ref, qdd_ref inputs), quintic (q_start → q_goal in motion_time, then hold_time) or sine (q_start + amplitude (1 − cos 2π frequency t) for duration)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rmc.TrajectorySource" start="1"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable name="trajectory.q_start[1]" valueReference="151" description="start of the built-in quintic and sine, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable name="trajectory.q_start[2]" valueReference="152" description="start of the built-in quintic and sine, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable name="trajectory.q_start[3]" valueReference="153" description="start of the built-in quintic and sine, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable name="trajectory.q_start[4]" valueReference="154" description="start of the built-in quintic and sine, joint 4" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="-0.2199"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable name="trajectory.q_start[5]" valueReference="155" description="start of the built-in quintic and sine, joint 5" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable name="trajectory.q_start[6]" valueReference="156" description="start of the built-in quintic and sine, joint 6" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.17099999999999999"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable name="trajectory.q_start[7]" valueReference="157" description="start of the built-in quintic and sine, joint 7" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable name="trajectory.q_goal[1]" valueReference="158" description="goal of the built-in quintic, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.5"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable name="trajectory.q_goal[2]" valueReference="159" description="goal of the built-in quintic, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.5"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable name="trajectory.q_goal[3]" valueReference="160" description="goal of the built-in quintic, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.5"/>
    </ScalarVariable>
    <!-- index 162 -->
    <ScalarVariable name="trajectory.q_goal[4]" valueReference="161" description="goal of the built-in quintic, joint 4" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="-0.2199"/>
    </ScalarVariable>
    <!-- index 163 -->
    <ScalarVariable name="trajectory.q_goal[5]" valueReference="162" description="goal of the built-in quintic, joint 5" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.5"/>
    </ScalarVariable>
    <!-- index 164 -->
    <ScalarVariable name="trajectory.q_goal[6]" valueReference="163" description="goal of the built-in quintic, joint 6" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.671"/>
    </ScalarVariable>
    <!-- index 165 -->
    <ScalarVariable name="trajectory.q_goal[7]" valueReference="164" description="goal of the built-in quintic, joint 7" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.5"/>
    </ScalarVariable>
    <!-- index 166 -->
    <ScalarVariable name="trajectory.motion_time" valueReference="165" description="duration of the quintic motion" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 167 -->
    <ScalarVariable name="trajectory.hold_time" valueReference="166" description="hold of q_goal after the quintic" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 168 -->
    <ScalarVariable name="trajectory.amplitude[1]" valueReference="167" description="signed amplitude of the built-in sine, joint 1 (q stays within q_start + [0, 2 amplitude])" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.3"/>
    </ScalarVariable>
    <!-- index 169 -->
    <ScalarVariable name="trajectory.amplitude[2]" valueReference="168" description="signed amplitude of the built-in sine, joint 2 (q stays within q_start + [0, 2 amplitude])" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.3"/>
    </ScalarVariable>
    <!-- index 170 -->
    <ScalarVariable name="trajectory.amplitude[3]" valueReference="169" description="signed amplitude of the built-in sine, joint 3 (q stays within q_start + [0, 2 amplitude])" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.3"/>
    </ScalarVariable>
    <!-- index 171 -->
    <ScalarVariable name="trajectory.amplitude[4]" valueReference="170" description="signed amplitude of the built-in sine, joint 4 (q stays within q_start + [0, 2 amplitude])" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="-0.3"/>
    </ScalarVariable>
    <!-- index 172 -->
    <ScalarVariable name="trajectory.amplitude[5]" valueReference="171" description="signed amplitude of the built-in sine, joint 5 (q stays within q_start + [0, 2 amplitude])" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.3"/>
    </ScalarVariable>
    <!-- index 173 -->
    <ScalarVariable name="trajectory.amplitude[6]" valueReference="172" description="signed amplitude of the built-in sine, joint 6 (q stays within q_start + [0, 2 amplitude])" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.3"/>
    </ScalarVariable>
    <!-- index 174 -->
    <ScalarVariable name="trajectory.amplitude[7]" valueReference="173" description="signed amplitude of the built-in sine, joint 7 (q stays within q_start + [0, 2 amplitude])" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.3"/>
    </ScalarVariable>
    <!-- index 175 -->
    <ScalarVariable name="trajectory.frequency" valueReference="174" description="frequency of the built-in sine" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Frequency" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 176 -->
    <ScalarVariable name="trajectory.duration" valueReference="175" description="duration of the built-in sine (then held at rest)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" min="0.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 177 -->
    <ScalarVariable name="common.velocity_estimator" valueReference="176" description="velocity the laws use: &quot;measured&quot; q̇ (default), &quot;differentiator&quot; (low-passed backward difference of q) or &quot;observer&quot; (Luenberger observer on the model) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rmc.velocity_estimator" start="1"/>
    </ScalarVariable>
    <!-- index 178 -->
    <ScalarVariable name="common.velocity_cutoff_hz" valueReference="177" description="differentiator cutoff, below rate/2 (default rate/20 for order 1, rate/5 for order 2) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 179 -->
    <ScalarVariable name="common.differentiator_order" valueReference="178" description="differentiator low-pass order: 1 (default) or 2 (Butterworth) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 180 -->
    <ScalarVariable name="common.observer_bandwidth" valueReference="179" description="observer error-dynamics double pole ω_o (default 2π rate/20) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="314.15926535897927"/>
    </ScalarVariable>
    <!-- index 181 -->
    <ScalarVariable name="common.friction_compensation" valueReference="180" description="add the model&apos;s friction τ_f(v) to the command (default true; false for adaptive, which estimates the friction itself, and pid-cascade, whose torque feedforward has the viscous friction) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 182 -->
    <ScalarVariable name="common.friction_velocity" valueReference="181" description="v of the friction feedforward: &quot;reference&quot; q̇_d (default) or &quot;measured&quot; (the velocity the law uses) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rmc.friction_velocity" start="1"/>
    </ScalarVariable>
    <!-- index 183 -->
    <ScalarVariable name="common.torque_limit[1]" valueReference="182" description="|τ| limit (default the URDF effort limit) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" start="87.0"/>
    </ScalarVariable>
    <!-- index 184 -->
    <ScalarVariable name="common.torque_limit[2]" valueReference="183" description="|τ| limit (default the URDF effort limit) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" start="87.0"/>
    </ScalarVariable>
    <!-- index 185 -->
    <ScalarVariable name="common.torque_limit[3]" valueReference="184" description="|τ| limit (default the URDF effort limit) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" start="87.0"/>
    </ScalarVariable>
    <!-- index 186 -->
    <ScalarVariable name="common.torque_limit[4]" valueReference="185" description="|τ| limit (default the URDF effort limit) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" start="87.0"/>
    </ScalarVariable>
    <!-- index 187 -->
    <ScalarVariable name="common.torque_limit[5]" valueReference="186" description="|τ| limit (default the URDF effort limit) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" start="12.0"/>
    </ScalarVariable>
    <!-- index 188 -->
    <ScalarVariable name="common.torque_limit[6]" valueReference="187" description="|τ| limit (default the URDF effort limit) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" start="12.0"/>
    </ScalarVariable>
    <!-- index 189 -->
    <ScalarVariable name="common.torque_limit[7]" valueReference="188" description="|τ| limit (default the URDF effort limit) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" start="12.0"/>
    </ScalarVariable>
    <!-- index 190 -->
    <ScalarVariable name="common.velocity_limit[1]" valueReference="189" description="|q̇| limit, enforced through the command&apos;s model acceleration (default none; e.g. the URDF velocity limits) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 191 -->
    <ScalarVariable name="common.velocity_limit[2]" valueReference="190" description="|q̇| limit, enforced through the command&apos;s model acceleration (default none; e.g. the URDF velocity limits) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 192 -->
    <ScalarVariable name="common.velocity_limit[3]" valueReference="191" description="|q̇| limit, enforced through the command&apos;s model acceleration (default none; e.g. the URDF velocity limits) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 193 -->
    <ScalarVariable name="common.velocity_limit[4]" valueReference="192" description="|q̇| limit, enforced through the command&apos;s model acceleration (default none; e.g. the URDF velocity limits) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 194 -->
    <ScalarVariable name="common.velocity_limit[5]" valueReference="193" description="|q̇| limit, enforced through the command&apos;s model acceleration (default none; e.g. the URDF velocity limits) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 195 -->
    <ScalarVariable name="common.velocity_limit[6]" valueReference="194" description="|q̇| limit, enforced through the command&apos;s model acceleration (default none; e.g. the URDF velocity limits) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 196 -->
    <ScalarVariable name="common.velocity_limit[7]" valueReference="195" description="|q̇| limit, enforced through the command&apos;s model acceleration (default none; e.g. the URDF velocity limits) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 197 -->
    <ScalarVariable name="common.velocity_limit_time" valueReference="196" description="time constant τ_v of the approach to the velocity limit (default 10 T) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.01"/>
    </ScalarVariable>
    <!-- index 198 -->
    <ScalarVariable name="common.acceleration_limit[1]" valueReference="197" description="|q̈| of the command in the model (default none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 199 -->
    <ScalarVariable name="common.acceleration_limit[2]" valueReference="198" description="|q̈| of the command in the model (default none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 200 -->
    <ScalarVariable name="common.acceleration_limit[3]" valueReference="199" description="|q̈| of the command in the model (default none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 201 -->
    <ScalarVariable name="common.acceleration_limit[4]" valueReference="200" description="|q̈| of the command in the model (default none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 202 -->
    <ScalarVariable name="common.acceleration_limit[5]" valueReference="201" description="|q̈| of the command in the model (default none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 203 -->
    <ScalarVariable name="common.acceleration_limit[6]" valueReference="202" description="|q̈| of the command in the model (default none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 204 -->
    <ScalarVariable name="common.acceleration_limit[7]" valueReference="203" description="|q̈| of the command in the model (default none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <!-- index 205 -->
    <ScalarVariable name="common.soft_stop_margin[1]" valueReference="204" description="soft stops act within this distance of a position limit (default 5 % of the range; 0 disables) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.28973"/>
    </ScalarVariable>
    <!-- index 206 -->
    <ScalarVariable name="common.soft_stop_margin[2]" valueReference="205" description="soft stops act within this distance of a position limit (default 5 % of the range; 0 disables) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.17628"/>
    </ScalarVariable>
    <!-- index 207 -->
    <ScalarVariable name="common.soft_stop_margin[3]" valueReference="206" description="soft stops act within this distance of a position limit (default 5 % of the range; 0 disables) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.28973"/>
    </ScalarVariable>
    <!-- index 208 -->
    <ScalarVariable name="common.soft_stop_margin[4]" valueReference="207" description="soft stops act within this distance of a position limit (default 5 % of the range; 0 disables) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.1501"/>
    </ScalarVariable>
    <!-- index 209 -->
    <ScalarVariable name="common.soft_stop_margin[5]" valueReference="208" description="soft stops act within this distance of a position limit (default 5 % of the range; 0 disables) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.28973"/>
    </ScalarVariable>
    <!-- index 210 -->
    <ScalarVariable name="common.soft_stop_margin[6]" valueReference="209" description="soft stops act within this distance of a position limit (default 5 % of the range; 0 disables) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.1885"/>
    </ScalarVariable>
    <!-- index 211 -->
    <ScalarVariable name="common.soft_stop_margin[7]" valueReference="210" description="soft stops act within this distance of a position limit (default 5 % of the range; 0 disables) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.28973"/>
    </ScalarVariable>
    <!-- index 212 -->
    <ScalarVariable name="common.soft_stop_stiffness[1]" valueReference="211" description="soft stop spring K_s (default 16 M̄ ω_s², within T² λ_max(M⁻¹K_s) ≤ 1/4) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="197.39472222875924"/>
    </ScalarVariable>
    <!-- index 213 -->
    <ScalarVariable name="common.soft_stop_stiffness[2]" valueReference="212" description="soft stop spring K_s (default 16 M̄ ω_s², within T² λ_max(M⁻¹K_s) ≤ 1/4) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="16231.278062756122"/>
    </ScalarVariable>
    <!-- index 214 -->
    <ScalarVariable name="common.soft_stop_stiffness[3]" valueReference="213" description="soft stop spring K_s (default 16 M̄ ω_s², within T² λ_max(M⁻¹K_s) ≤ 1/4) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="110.97374256869715"/>
    </ScalarVariable>
    <!-- index 215 -->
    <ScalarVariable name="common.soft_stop_stiffness[4]" valueReference="214" description="soft stop spring K_s (default 16 M̄ ω_s², within T² λ_max(M⁻¹K_s) ≤ 1/4) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="3893.8685352107723"/>
    </ScalarVariable>
    <!-- index 216 -->
    <ScalarVariable name="common.soft_stop_stiffness[5]" valueReference="215" description="soft stop spring K_s (default 16 M̄ ω_s², within T² λ_max(M⁻¹K_s) ≤ 1/4) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="1428.709279551749"/>
    </ScalarVariable>
    <!-- index 217 -->
    <ScalarVariable name="common.soft_stop_stiffness[6]" valueReference="216" description="soft stop spring K_s (default 16 M̄ ω_s², within T² λ_max(M⁻¹K_s) ≤ 1/4) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="3020.092086963268"/>
    </ScalarVariable>
    <!-- index 218 -->
    <ScalarVariable name="common.soft_stop_stiffness[7]" valueReference="217" description="soft stop spring K_s (default 16 M̄ ω_s², within T² λ_max(M⁻¹K_s) ≤ 1/4) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="798.9585545496435"/>
    </ScalarVariable>
    <!-- index 219 -->
    <ScalarVariable name="common.soft_stop_damping[1]" valueReference="218" description="soft stop damper D_s (default 2 ω_s M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="8.835215927524455"/>
    </ScalarVariable>
    <!-- index 220 -->
    <ScalarVariable name="common.soft_stop_damping[2]" valueReference="219" description="soft stop damper D_s (default 2 ω_s M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="90.9726717201334"/>
    </ScalarVariable>
    <!-- index 221 -->
    <ScalarVariable name="common.soft_stop_damping[3]" valueReference="220" description="soft stop damper D_s (default 2 ω_s M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="4.7950777845680825"/>
    </ScalarVariable>
    <!-- index 222 -->
    <ScalarVariable name="common.soft_stop_damping[4]" valueReference="221" description="soft stop damper D_s (default 2 ω_s M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="29.626785896774365"/>
    </ScalarVariable>
    <!-- index 223 -->
    <ScalarVariable name="common.soft_stop_damping[5]" valueReference="222" description="soft stop damper D_s (default 2 ω_s M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="3.880174591618271"/>
    </ScalarVariable>
    <!-- index 224 -->
    <ScalarVariable name="common.soft_stop_damping[6]" valueReference="223" description="soft stop damper D_s (default 2 ω_s M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="6.384201984759298"/>
    </ScalarVariable>
    <!-- index 225 -->
    <ScalarVariable name="common.soft_stop_damping[7]" valueReference="224" description="soft stop damper D_s (default 2 ω_s M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.1554609896306374"/>
    </ScalarVariable>
    <!-- index 226 -->
    <ScalarVariable name="common.gain_scheduling" valueReference="225" description="scale PD-type laws&apos; feedback gains by min(1, c m_i(q)/M̄_ii), m_i = 1/(M⁻¹)_ii the apparent inertia, c = 0.5/(2 T ω_max) (default true for the PD-type joint-space laws, which apply it) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 227 -->
    <ScalarVariable name="pd_gravity.omega_n[1]" valueReference="226" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="11.199471790170923"/>
    </ScalarVariable>
    <!-- index 228 -->
    <ScalarVariable name="pd_gravity.omega_n[2]" valueReference="227" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="20.14310931776812"/>
    </ScalarVariable>
    <!-- index 229 -->
    <ScalarVariable name="pd_gravity.omega_n[3]" valueReference="228" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="10.975137064468903"/>
    </ScalarVariable>
    <!-- index 230 -->
    <ScalarVariable name="pd_gravity.omega_n[4]" valueReference="229" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="18.75764782311419"/>
    </ScalarVariable>
    <!-- index 231 -->
    <ScalarVariable name="pd_gravity.omega_n[5]" valueReference="230" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="23.309604475766413"/>
    </ScalarVariable>
    <!-- index 232 -->
    <ScalarVariable name="pd_gravity.omega_n[6]" valueReference="231" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="21.881870052333525"/>
    </ScalarVariable>
    <!-- index 233 -->
    <ScalarVariable name="pd_gravity.omega_n[7]" valueReference="232" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="24.922447031061477"/>
    </ScalarVariable>
    <!-- index 234 -->
    <ScalarVariable name="pd_gravity.zeta[1]" valueReference="233" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 235 -->
    <ScalarVariable name="pd_gravity.zeta[2]" valueReference="234" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 236 -->
    <ScalarVariable name="pd_gravity.zeta[3]" valueReference="235" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 237 -->
    <ScalarVariable name="pd_gravity.zeta[4]" valueReference="236" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 238 -->
    <ScalarVariable name="pd_gravity.zeta[5]" valueReference="237" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 239 -->
    <ScalarVariable name="pd_gravity.zeta[6]" valueReference="238" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 240 -->
    <ScalarVariable name="pd_gravity.zeta[7]" valueReference="239" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 241 -->
    <ScalarVariable name="pd_gravity.Kp[1]" valueReference="240" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="198.40557476619767"/>
    </ScalarVariable>
    <!-- index 242 -->
    <ScalarVariable name="pd_gravity.Kp[2]" valueReference="241" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="827.5270364815484"/>
    </ScalarVariable>
    <!-- index 243 -->
    <ScalarVariable name="pd_gravity.Kp[3]" valueReference="242" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="99.82767974456497"/>
    </ScalarVariable>
    <!-- index 244 -->
    <ScalarVariable name="pd_gravity.Kp[4]" valueReference="243" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="317.2521250993844"/>
    </ScalarVariable>
    <!-- index 245 -->
    <ScalarVariable name="pd_gravity.Kp[5]" valueReference="244" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="22.90279413824643"/>
    </ScalarVariable>
    <!-- index 246 -->
    <ScalarVariable name="pd_gravity.Kp[6]" valueReference="245" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="25.847700500808802"/>
    </ScalarVariable>
    <!-- index 247 -->
    <ScalarVariable name="pd_gravity.Kp[7]" valueReference="246" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="4.151716389689963"/>
    </ScalarVariable>
    <!-- index 248 -->
    <ScalarVariable name="pd_gravity.Kd[1]" valueReference="247" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="35.431237916117766"/>
    </ScalarVariable>
    <!-- index 249 -->
    <ScalarVariable name="pd_gravity.Kd[2]" valueReference="248" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="82.16477639344306"/>
    </ScalarVariable>
    <!-- index 250 -->
    <ScalarVariable name="pd_gravity.Kd[3]" valueReference="249" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="18.1916051085592"/>
    </ScalarVariable>
    <!-- index 251 -->
    <ScalarVariable name="pd_gravity.Kd[4]" valueReference="250" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="33.826429421331724"/>
    </ScalarVariable>
    <!-- index 252 -->
    <ScalarVariable name="pd_gravity.Kd[5]" valueReference="251" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.965095045868932"/>
    </ScalarVariable>
    <!-- index 253 -->
    <ScalarVariable name="pd_gravity.Kd[6]" valueReference="252" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="2.362476373270698"/>
    </ScalarVariable>
    <!-- index 254 -->
    <ScalarVariable name="pd_gravity.Kd[7]" valueReference="253" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="0.3331708467082365"/>
    </ScalarVariable>
    <!-- index 255 -->
    <ScalarVariable name="pd_gravity.velocity_reference" valueReference="254" description="damp q̇_d − q̇ instead of q̇ (default true; equal for a constant q_d) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 256 -->
    <ScalarVariable name="computed_torque.omega_n[1]" valueReference="255" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 257 -->
    <ScalarVariable name="computed_torque.omega_n[2]" valueReference="256" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 258 -->
    <ScalarVariable name="computed_torque.omega_n[3]" valueReference="257" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 259 -->
    <ScalarVariable name="computed_torque.omega_n[4]" valueReference="258" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 260 -->
    <ScalarVariable name="computed_torque.omega_n[5]" valueReference="259" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 261 -->
    <ScalarVariable name="computed_torque.omega_n[6]" valueReference="260" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 262 -->
    <ScalarVariable name="computed_torque.omega_n[7]" valueReference="261" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 263 -->
    <ScalarVariable name="computed_torque.zeta[1]" valueReference="262" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 264 -->
    <ScalarVariable name="computed_torque.zeta[2]" valueReference="263" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 265 -->
    <ScalarVariable name="computed_torque.zeta[3]" valueReference="264" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 266 -->
    <ScalarVariable name="computed_torque.zeta[4]" valueReference="265" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 267 -->
    <ScalarVariable name="computed_torque.zeta[5]" valueReference="266" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 268 -->
    <ScalarVariable name="computed_torque.zeta[6]" valueReference="267" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 269 -->
    <ScalarVariable name="computed_torque.zeta[7]" valueReference="268" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 270 -->
    <ScalarVariable name="computed_torque.Kp[1]" valueReference="269" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 271 -->
    <ScalarVariable name="computed_torque.Kp[2]" valueReference="270" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 272 -->
    <ScalarVariable name="computed_torque.Kp[3]" valueReference="271" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 273 -->
    <ScalarVariable name="computed_torque.Kp[4]" valueReference="272" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 274 -->
    <ScalarVariable name="computed_torque.Kp[5]" valueReference="273" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 275 -->
    <ScalarVariable name="computed_torque.Kp[6]" valueReference="274" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 276 -->
    <ScalarVariable name="computed_torque.Kp[7]" valueReference="275" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 277 -->
    <ScalarVariable name="computed_torque.Kd[1]" valueReference="276" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 278 -->
    <ScalarVariable name="computed_torque.Kd[2]" valueReference="277" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 279 -->
    <ScalarVariable name="computed_torque.Kd[3]" valueReference="278" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 280 -->
    <ScalarVariable name="computed_torque.Kd[4]" valueReference="279" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 281 -->
    <ScalarVariable name="computed_torque.Kd[5]" valueReference="280" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 282 -->
    <ScalarVariable name="computed_torque.Kd[6]" valueReference="281" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 283 -->
    <ScalarVariable name="computed_torque.Kd[7]" valueReference="282" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 284 -->
    <ScalarVariable name="pid.omega_n[1]" valueReference="283" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="11.199471790170923"/>
    </ScalarVariable>
    <!-- index 285 -->
    <ScalarVariable name="pid.omega_n[2]" valueReference="284" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="20.14310931776812"/>
    </ScalarVariable>
    <!-- index 286 -->
    <ScalarVariable name="pid.omega_n[3]" valueReference="285" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="10.975137064468903"/>
    </ScalarVariable>
    <!-- index 287 -->
    <ScalarVariable name="pid.omega_n[4]" valueReference="286" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="18.75764782311419"/>
    </ScalarVariable>
    <!-- index 288 -->
    <ScalarVariable name="pid.omega_n[5]" valueReference="287" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="23.309604475766413"/>
    </ScalarVariable>
    <!-- index 289 -->
    <ScalarVariable name="pid.omega_n[6]" valueReference="288" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="21.881870052333525"/>
    </ScalarVariable>
    <!-- index 290 -->
    <ScalarVariable name="pid.omega_n[7]" valueReference="289" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="24.922447031061477"/>
    </ScalarVariable>
    <!-- index 291 -->
    <ScalarVariable name="pid.zeta[1]" valueReference="290" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 292 -->
    <ScalarVariable name="pid.zeta[2]" valueReference="291" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 293 -->
    <ScalarVariable name="pid.zeta[3]" valueReference="292" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 294 -->
    <ScalarVariable name="pid.zeta[4]" valueReference="293" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 295 -->
    <ScalarVariable name="pid.zeta[5]" valueReference="294" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 296 -->
    <ScalarVariable name="pid.zeta[6]" valueReference="295" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 297 -->
    <ScalarVariable name="pid.zeta[7]" valueReference="296" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 298 -->
    <ScalarVariable name="pid.Kp[1]" valueReference="297" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="198.40557476619767"/>
    </ScalarVariable>
    <!-- index 299 -->
    <ScalarVariable name="pid.Kp[2]" valueReference="298" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="827.5270364815484"/>
    </ScalarVariable>
    <!-- index 300 -->
    <ScalarVariable name="pid.Kp[3]" valueReference="299" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="99.82767974456497"/>
    </ScalarVariable>
    <!-- index 301 -->
    <ScalarVariable name="pid.Kp[4]" valueReference="300" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="317.2521250993844"/>
    </ScalarVariable>
    <!-- index 302 -->
    <ScalarVariable name="pid.Kp[5]" valueReference="301" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="22.90279413824643"/>
    </ScalarVariable>
    <!-- index 303 -->
    <ScalarVariable name="pid.Kp[6]" valueReference="302" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="25.847700500808802"/>
    </ScalarVariable>
    <!-- index 304 -->
    <ScalarVariable name="pid.Kp[7]" valueReference="303" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="4.151716389689963"/>
    </ScalarVariable>
    <!-- index 305 -->
    <ScalarVariable name="pid.Kd[1]" valueReference="304" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="35.431237916117766"/>
    </ScalarVariable>
    <!-- index 306 -->
    <ScalarVariable name="pid.Kd[2]" valueReference="305" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="82.16477639344306"/>
    </ScalarVariable>
    <!-- index 307 -->
    <ScalarVariable name="pid.Kd[3]" valueReference="306" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="18.1916051085592"/>
    </ScalarVariable>
    <!-- index 308 -->
    <ScalarVariable name="pid.Kd[4]" valueReference="307" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="33.826429421331724"/>
    </ScalarVariable>
    <!-- index 309 -->
    <ScalarVariable name="pid.Kd[5]" valueReference="308" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.965095045868932"/>
    </ScalarVariable>
    <!-- index 310 -->
    <ScalarVariable name="pid.Kd[6]" valueReference="309" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="2.362476373270698"/>
    </ScalarVariable>
    <!-- index 311 -->
    <ScalarVariable name="pid.Kd[7]" valueReference="310" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="0.3331708467082365"/>
    </ScalarVariable>
    <!-- index 312 -->
    <ScalarVariable name="pid.Ki[1]" valueReference="311" description="integral gain K_I (default K_P ω · 4/27 without gravity, critically damped for ζ = 1; K_P ω/27 with gravity; ω = √(K_P/M̄)) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/(rad.s)" min="0.0" start="82.29769028172883"/>
    </ScalarVariable>
    <!-- index 313 -->
    <ScalarVariable name="pid.Ki[2]" valueReference="312" description="integral gain K_I (default K_P ω · 4/27 without gravity, critically damped for ζ = 1; K_P ω/27 with gravity; ω = √(K_P/M̄)) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/(rad.s)" min="0.0" start="617.3691688613524"/>
    </ScalarVariable>
    <!-- index 314 -->
    <ScalarVariable name="pid.Ki[3]" valueReference="313" description="integral gain K_I (default K_P ω · 4/27 without gravity, critically damped for ζ = 1; K_P ω/27 with gravity; ω = √(K_P/M̄)) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/(rad.s)" min="0.0" start="40.57860992683357"/>
    </ScalarVariable>
    <!-- index 315 -->
    <ScalarVariable name="pid.Ki[4]" valueReference="314" description="integral gain K_I (default K_P ω · 4/27 without gravity, critically damped for ζ = 1; K_P ω/27 with gravity; ω = √(K_P/M̄)) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/(rad.s)" min="0.0" start="220.40383828699325"/>
    </ScalarVariable>
    <!-- index 316 -->
    <ScalarVariable name="pid.Ki[5]" valueReference="315" description="integral gain K_I (default K_P ω · 4/27 without gravity, critically damped for ζ = 1; K_P ω/27 with gravity; ω = √(K_P/M̄)) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/(rad.s)" min="0.0" start="19.772410101941695"/>
    </ScalarVariable>
    <!-- index 317 -->
    <ScalarVariable name="pid.Ki[6]" valueReference="316" description="integral gain K_I (default K_P ω · 4/27 without gravity, critically damped for ζ = 1; K_P ω/27 with gravity; ω = √(K_P/M̄)) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/(rad.s)" min="0.0" start="20.948000870753123"/>
    </ScalarVariable>
    <!-- index 318 -->
    <ScalarVariable name="pid.Ki[7]" valueReference="317" description="integral gain K_I (default K_P ω · 4/27 without gravity, critically damped for ζ = 1; K_P ω/27 with gravity; ω = √(K_P/M̄)) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/(rad.s)" min="0.0" start="3.832256733705107"/>
    </ScalarVariable>
    <!-- index 319 -->
    <ScalarVariable name="pid.gravity" valueReference="318" description="add ĝ(q) (default true); false: model-free, the integral (preloaded with ĝ(q) at activation) removes the gravity error [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 320 -->
    <ScalarVariable name="pid.anti_windup" valueReference="319" description="anti-windup of the integral under the torque limit (default back-calculation) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rmc.anti_windup" start="1"/>
    </ScalarVariable>
    <!-- index 321 -->
    <ScalarVariable name="pid.Tt[1]" valueReference="320" description="tracking time constant of back-calculation (default √(T_i T_d) = √(K_D/K_I), at least the period) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.6561442687679991"/>
    </ScalarVariable>
    <!-- index 322 -->
    <ScalarVariable name="pid.Tt[2]" valueReference="321" description="tracking time constant of back-calculation (default √(T_i T_d) = √(K_D/K_I), at least the period) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.36481305405355136"/>
    </ScalarVariable>
    <!-- index 323 -->
    <ScalarVariable name="pid.Tt[3]" valueReference="322" description="tracking time constant of back-calculation (default √(T_i T_d) = √(K_D/K_I), at least the period) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.6695560324380454"/>
    </ScalarVariable>
    <!-- index 324 -->
    <ScalarVariable name="pid.Tt[4]" valueReference="323" description="tracking time constant of back-calculation (default √(T_i T_d) = √(K_D/K_I), at least the period) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.39175856683343596"/>
    </ScalarVariable>
    <!-- index 325 -->
    <ScalarVariable name="pid.Tt[5]" valueReference="324" description="tracking time constant of back-calculation (default √(T_i T_d) = √(K_D/K_I), at least the period) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.31525499439466226"/>
    </ScalarVariable>
    <!-- index 326 -->
    <ScalarVariable name="pid.Tt[6]" valueReference="325" description="tracking time constant of back-calculation (default √(T_i T_d) = √(K_D/K_I), at least the period) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.3358245529643788"/>
    </ScalarVariable>
    <!-- index 327 -->
    <ScalarVariable name="pid.Tt[7]" valueReference="326" description="tracking time constant of back-calculation (default √(T_i T_d) = √(K_D/K_I), at least the period) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.2948534395194401"/>
    </ScalarVariable>
    <!-- index 328 -->
    <ScalarVariable name="pid_cascade.structure" valueReference="327" description="loops: pi, p-pi (default), p-p-pi, pi-pi-pi (Siciliano §8.3.1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rmc.structure" start="2"/>
    </ScalarVariable>
    <!-- index 329 -->
    <ScalarVariable name="pid_cascade.omega_n[1]" valueReference="328" description="natural frequency of the pole placement (default: the sampled bound on the high-frequency velocity gain, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="9.840389213306505"/>
    </ScalarVariable>
    <!-- index 330 -->
    <ScalarVariable name="pid_cascade.omega_n[2]" valueReference="329" description="natural frequency of the pole placement (default: the sampled bound on the high-frequency velocity gain, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="18.915823089563315"/>
    </ScalarVariable>
    <!-- index 331 -->
    <ScalarVariable name="pid_cascade.omega_n[3]" valueReference="330" description="natural frequency of the pole placement (default: the sampled bound on the high-frequency velocity gain, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="9.522909070199782"/>
    </ScalarVariable>
    <!-- index 332 -->
    <ScalarVariable name="pid_cascade.omega_n[4]" valueReference="331" description="natural frequency of the pole placement (default: the sampled bound on the high-frequency velocity gain, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="17.23854766749241"/>
    </ScalarVariable>
    <!-- index 333 -->
    <ScalarVariable name="pid_cascade.omega_n[5]" valueReference="332" description="natural frequency of the pole placement (default: the sampled bound on the high-frequency velocity gain, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="23.02241648813697"/>
    </ScalarVariable>
    <!-- index 334 -->
    <ScalarVariable name="pid_cascade.omega_n[6]" valueReference="333" description="natural frequency of the pole placement (default: the sampled bound on the high-frequency velocity gain, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="21.198506580243954"/>
    </ScalarVariable>
    <!-- index 335 -->
    <ScalarVariable name="pid_cascade.omega_n[7]" valueReference="334" description="natural frequency of the pole placement (default: the sampled bound on the high-frequency velocity gain, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="24.846007521377242"/>
    </ScalarVariable>
    <!-- index 336 -->
    <ScalarVariable name="pid_cascade.zeta[1]" valueReference="335" description="damping ratio of the dominant pair (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 337 -->
    <ScalarVariable name="pid_cascade.zeta[2]" valueReference="336" description="damping ratio of the dominant pair (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 338 -->
    <ScalarVariable name="pid_cascade.zeta[3]" valueReference="337" description="damping ratio of the dominant pair (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 339 -->
    <ScalarVariable name="pid_cascade.zeta[4]" valueReference="338" description="damping ratio of the dominant pair (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 340 -->
    <ScalarVariable name="pid_cascade.zeta[5]" valueReference="339" description="damping ratio of the dominant pair (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 341 -->
    <ScalarVariable name="pid_cascade.zeta[6]" valueReference="340" description="damping ratio of the dominant pair (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 342 -->
    <ScalarVariable name="pid_cascade.zeta[7]" valueReference="341" description="damping ratio of the dominant pair (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 343 -->
    <ScalarVariable name="pid_cascade.Kp[1]" valueReference="342" description="K_P of C_P (p-pi, p-p-pi: 1/s; pi: N.m/(rad.s); pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="3.280129737768835"/>
    </ScalarVariable>
    <!-- index 344 -->
    <ScalarVariable name="pid_cascade.Kp[2]" valueReference="343" description="K_P of C_P (p-pi, p-p-pi: 1/s; pi: N.m/(rad.s); pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="6.305274363187771"/>
    </ScalarVariable>
    <!-- index 345 -->
    <ScalarVariable name="pid_cascade.Kp[3]" valueReference="344" description="K_P of C_P (p-pi, p-p-pi: 1/s; pi: N.m/(rad.s); pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="3.1743030233999274"/>
    </ScalarVariable>
    <!-- index 346 -->
    <ScalarVariable name="pid_cascade.Kp[4]" valueReference="345" description="K_P of C_P (p-pi, p-p-pi: 1/s; pi: N.m/(rad.s); pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="5.746182555830803"/>
    </ScalarVariable>
    <!-- index 347 -->
    <ScalarVariable name="pid_cascade.Kp[5]" valueReference="346" description="K_P of C_P (p-pi, p-p-pi: 1/s; pi: N.m/(rad.s); pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="7.67413882937899"/>
    </ScalarVariable>
    <!-- index 348 -->
    <ScalarVariable name="pid_cascade.Kp[6]" valueReference="347" description="K_P of C_P (p-pi, p-p-pi: 1/s; pi: N.m/(rad.s); pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="7.066168860081318"/>
    </ScalarVariable>
    <!-- index 349 -->
    <ScalarVariable name="pid_cascade.Kp[7]" valueReference="348" description="K_P of C_P (p-pi, p-p-pi: 1/s; pi: N.m/(rad.s); pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="8.282002507125748"/>
    </ScalarVariable>
    <!-- index 350 -->
    <ScalarVariable name="pid_cascade.Tp[1]" valueReference="349" description="T_P of C_P (pi, pi-pi-pi) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 351 -->
    <ScalarVariable name="pid_cascade.Tp[2]" valueReference="350" description="T_P of C_P (pi, pi-pi-pi) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 352 -->
    <ScalarVariable name="pid_cascade.Tp[3]" valueReference="351" description="T_P of C_P (pi, pi-pi-pi) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 353 -->
    <ScalarVariable name="pid_cascade.Tp[4]" valueReference="352" description="T_P of C_P (pi, pi-pi-pi) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 354 -->
    <ScalarVariable name="pid_cascade.Tp[5]" valueReference="353" description="T_P of C_P (pi, pi-pi-pi) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 355 -->
    <ScalarVariable name="pid_cascade.Tp[6]" valueReference="354" description="T_P of C_P (pi, pi-pi-pi) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 356 -->
    <ScalarVariable name="pid_cascade.Tp[7]" valueReference="355" description="T_P of C_P (pi, pi-pi-pi) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 357 -->
    <ScalarVariable name="pid_cascade.Kv[1]" valueReference="356" description="K_V of C_V (p-pi: N.m/rad; p-p-pi: 1/s; pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="114.88004745575225"/>
    </ScalarVariable>
    <!-- index 358 -->
    <ScalarVariable name="pid_cascade.Kv[2]" valueReference="357" description="K_V of C_V (p-pi: N.m/rad; p-p-pi: 1/s; pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="547.3195017946316"/>
    </ScalarVariable>
    <!-- index 359 -->
    <ScalarVariable name="pid_cascade.Kv[3]" valueReference="358" description="K_V of C_V (p-pi: N.m/rad; p-p-pi: 1/s; pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="56.36786815916845"/>
    </ScalarVariable>
    <!-- index 360 -->
    <ScalarVariable name="pid_cascade.Kv[4]" valueReference="359" description="K_V of C_V (p-pi: N.m/rad; p-p-pi: 1/s; pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="200.96035818298296"/>
    </ScalarVariable>
    <!-- index 361 -->
    <ScalarVariable name="pid_cascade.Kv[5]" valueReference="360" description="K_V of C_V (p-pi: N.m/rad; p-p-pi: 1/s; pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="16.756439263733725"/>
    </ScalarVariable>
    <!-- index 362 -->
    <ScalarVariable name="pid_cascade.Kv[6]" valueReference="361" description="K_V of C_V (p-pi: N.m/rad; p-p-pi: 1/s; pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="18.19385962394658"/>
    </ScalarVariable>
    <!-- index 363 -->
    <ScalarVariable name="pid_cascade.Kv[7]" valueReference="362" description="K_V of C_V (p-pi: N.m/rad; p-p-pi: 1/s; pi-pi-pi: 1/s2; motor side) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="3.0947160217630234"/>
    </ScalarVariable>
    <!-- index 364 -->
    <ScalarVariable name="pid_cascade.Tv[1]" valueReference="363" description="T_V of C_V (p-pi, pi-pi-pi) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.3048659900508101"/>
    </ScalarVariable>
    <!-- index 365 -->
    <ScalarVariable name="pid_cascade.Tv[2]" valueReference="364" description="T_V of C_V (p-pi, pi-pi-pi) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.15859738092260078"/>
    </ScalarVariable>
    <!-- index 366 -->
    <ScalarVariable name="pid_cascade.Tv[3]" valueReference="365" description="T_V of C_V (p-pi, pi-pi-pi) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.3150297853192735"/>
    </ScalarVariable>
    <!-- index 367 -->
    <ScalarVariable name="pid_cascade.Tv[4]" valueReference="366" description="T_V of C_V (p-pi, pi-pi-pi) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.1740285816337794"/>
    </ScalarVariable>
    <!-- index 368 -->
    <ScalarVariable name="pid_cascade.Tv[5]" valueReference="367" description="T_V of C_V (p-pi, pi-pi-pi) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.1303077807469014"/>
    </ScalarVariable>
    <!-- index 369 -->
    <ScalarVariable name="pid_cascade.Tv[6]" valueReference="368" description="T_V of C_V (p-pi, pi-pi-pi) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.14151940320153797"/>
    </ScalarVariable>
    <!-- index 370 -->
    <ScalarVariable name="pid_cascade.Tv[7]" valueReference="369" description="T_V of C_V (p-pi, pi-pi-pi) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.12074374514371501"/>
    </ScalarVariable>
    <!-- index 371 -->
    <ScalarVariable name="pid_cascade.Ka[1]" valueReference="370" description="K_A of C_A (p-p-pi, pi-pi-pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 372 -->
    <ScalarVariable name="pid_cascade.Ka[2]" valueReference="371" description="K_A of C_A (p-p-pi, pi-pi-pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 373 -->
    <ScalarVariable name="pid_cascade.Ka[3]" valueReference="372" description="K_A of C_A (p-p-pi, pi-pi-pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 374 -->
    <ScalarVariable name="pid_cascade.Ka[4]" valueReference="373" description="K_A of C_A (p-p-pi, pi-pi-pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 375 -->
    <ScalarVariable name="pid_cascade.Ka[5]" valueReference="374" description="K_A of C_A (p-p-pi, pi-pi-pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 376 -->
    <ScalarVariable name="pid_cascade.Ka[6]" valueReference="375" description="K_A of C_A (p-p-pi, pi-pi-pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 377 -->
    <ScalarVariable name="pid_cascade.Ka[7]" valueReference="376" description="K_A of C_A (p-p-pi, pi-pi-pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 378 -->
    <ScalarVariable name="pid_cascade.Ta[1]" valueReference="377" description="T_A of C_A (default T_f: the zero cancels the filter pole) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 379 -->
    <ScalarVariable name="pid_cascade.Ta[2]" valueReference="378" description="T_A of C_A (default T_f: the zero cancels the filter pole) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 380 -->
    <ScalarVariable name="pid_cascade.Ta[3]" valueReference="379" description="T_A of C_A (default T_f: the zero cancels the filter pole) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 381 -->
    <ScalarVariable name="pid_cascade.Ta[4]" valueReference="380" description="T_A of C_A (default T_f: the zero cancels the filter pole) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 382 -->
    <ScalarVariable name="pid_cascade.Ta[5]" valueReference="381" description="T_A of C_A (default T_f: the zero cancels the filter pole) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 383 -->
    <ScalarVariable name="pid_cascade.Ta[6]" valueReference="382" description="T_A of C_A (default T_f: the zero cancels the filter pole) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 384 -->
    <ScalarVariable name="pid_cascade.Ta[7]" valueReference="383" description="T_A of C_A (default T_f: the zero cancels the filter pole) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 385 -->
    <ScalarVariable name="pid_cascade.Fe[1]" valueReference="384" description="emulated back-EMF damping F_e (pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 386 -->
    <ScalarVariable name="pid_cascade.Fe[2]" valueReference="385" description="emulated back-EMF damping F_e (pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 387 -->
    <ScalarVariable name="pid_cascade.Fe[3]" valueReference="386" description="emulated back-EMF damping F_e (pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 388 -->
    <ScalarVariable name="pid_cascade.Fe[4]" valueReference="387" description="emulated back-EMF damping F_e (pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 389 -->
    <ScalarVariable name="pid_cascade.Fe[5]" valueReference="388" description="emulated back-EMF damping F_e (pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 390 -->
    <ScalarVariable name="pid_cascade.Fe[6]" valueReference="389" description="emulated back-EMF damping F_e (pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 391 -->
    <ScalarVariable name="pid_cascade.Fe[7]" valueReference="390" description="emulated back-EMF damping F_e (pi; motor side) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 392 -->
    <ScalarVariable name="pid_cascade.Tf[1]" valueReference="391" description="velocity filter time constant for the acceleration estimate (default 1/(5ω)) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 393 -->
    <ScalarVariable name="pid_cascade.Tf[2]" valueReference="392" description="velocity filter time constant for the acceleration estimate (default 1/(5ω)) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 394 -->
    <ScalarVariable name="pid_cascade.Tf[3]" valueReference="393" description="velocity filter time constant for the acceleration estimate (default 1/(5ω)) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 395 -->
    <ScalarVariable name="pid_cascade.Tf[4]" valueReference="394" description="velocity filter time constant for the acceleration estimate (default 1/(5ω)) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 396 -->
    <ScalarVariable name="pid_cascade.Tf[5]" valueReference="395" description="velocity filter time constant for the acceleration estimate (default 1/(5ω)) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 397 -->
    <ScalarVariable name="pid_cascade.Tf[6]" valueReference="396" description="velocity filter time constant for the acceleration estimate (default 1/(5ω)) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 398 -->
    <ScalarVariable name="pid_cascade.Tf[7]" valueReference="397" description="velocity filter time constant for the acceleration estimate (default 1/(5ω)) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 399 -->
    <ScalarVariable name="pid_cascade.v_max[1]" valueReference="398" description="velocity command limit, motor side (default k_r × the URDF velocity limit; 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="2.175"/>
    </ScalarVariable>
    <!-- index 400 -->
    <ScalarVariable name="pid_cascade.v_max[2]" valueReference="399" description="velocity command limit, motor side (default k_r × the URDF velocity limit; 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="2.175"/>
    </ScalarVariable>
    <!-- index 401 -->
    <ScalarVariable name="pid_cascade.v_max[3]" valueReference="400" description="velocity command limit, motor side (default k_r × the URDF velocity limit; 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="2.175"/>
    </ScalarVariable>
    <!-- index 402 -->
    <ScalarVariable name="pid_cascade.v_max[4]" valueReference="401" description="velocity command limit, motor side (default k_r × the URDF velocity limit; 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="2.175"/>
    </ScalarVariable>
    <!-- index 403 -->
    <ScalarVariable name="pid_cascade.v_max[5]" valueReference="402" description="velocity command limit, motor side (default k_r × the URDF velocity limit; 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="2.61"/>
    </ScalarVariable>
    <!-- index 404 -->
    <ScalarVariable name="pid_cascade.v_max[6]" valueReference="403" description="velocity command limit, motor side (default k_r × the URDF velocity limit; 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="2.61"/>
    </ScalarVariable>
    <!-- index 405 -->
    <ScalarVariable name="pid_cascade.v_max[7]" valueReference="404" description="velocity command limit, motor side (default k_r × the URDF velocity limit; 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="2.61"/>
    </ScalarVariable>
    <!-- index 406 -->
    <ScalarVariable name="pid_cascade.a_max[1]" valueReference="405" description="acceleration command limit, motor side (default 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 407 -->
    <ScalarVariable name="pid_cascade.a_max[2]" valueReference="406" description="acceleration command limit, motor side (default 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 408 -->
    <ScalarVariable name="pid_cascade.a_max[3]" valueReference="407" description="acceleration command limit, motor side (default 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 409 -->
    <ScalarVariable name="pid_cascade.a_max[4]" valueReference="408" description="acceleration command limit, motor side (default 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 410 -->
    <ScalarVariable name="pid_cascade.a_max[5]" valueReference="409" description="acceleration command limit, motor side (default 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 411 -->
    <ScalarVariable name="pid_cascade.a_max[6]" valueReference="410" description="acceleration command limit, motor side (default 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 412 -->
    <ScalarVariable name="pid_cascade.a_max[7]" valueReference="411" description="acceleration command limit, motor side (default 0: none) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 413 -->
    <ScalarVariable name="pid_cascade.velocity_feedforward" valueReference="412" description="add q̇_md to the velocity command (default true) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 414 -->
    <ScalarVariable name="pid_cascade.acceleration_feedforward" valueReference="413" description="add q̈_md to the acceleration command (default true) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 415 -->
    <ScalarVariable name="pid_cascade.torque_feedforward" valueReference="414" description="add I q̈_md + F_m q̇_md to the motor torque (default true) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 416 -->
    <ScalarVariable name="pid_cascade.gravity" valueReference="415" description="add the gravity feedforward ĝ(q_d) (default true; false: gravity is rejected by the integral action) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 417 -->
    <ScalarVariable name="pid_cascade.anti_windup" valueReference="416" description="anti-windup of every integral (default back-calculation) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rmc.anti_windup" start="1"/>
    </ScalarVariable>
    <!-- index 418 -->
    <ScalarVariable name="pid_cascade.Tt_ratio" valueReference="417" description="back-calculation T_t of each loop as a multiple of its T_i (default 1, Åström–Hägglund&apos;s T_t = T_i for a PI) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 419 -->
    <ScalarVariable name="pid_cascade.outer_divider" valueReference="418" description="the position loop runs every outer_divider ticks (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="1000000" start="1"/>
    </ScalarVariable>
    <!-- index 420 -->
    <ScalarVariable name="partial_computed_torque.omega_n[1]" valueReference="419" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="11.199471790170923"/>
    </ScalarVariable>
    <!-- index 421 -->
    <ScalarVariable name="partial_computed_torque.omega_n[2]" valueReference="420" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="20.14310931776812"/>
    </ScalarVariable>
    <!-- index 422 -->
    <ScalarVariable name="partial_computed_torque.omega_n[3]" valueReference="421" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="10.975137064468903"/>
    </ScalarVariable>
    <!-- index 423 -->
    <ScalarVariable name="partial_computed_torque.omega_n[4]" valueReference="422" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="18.75764782311419"/>
    </ScalarVariable>
    <!-- index 424 -->
    <ScalarVariable name="partial_computed_torque.omega_n[5]" valueReference="423" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="23.309604475766413"/>
    </ScalarVariable>
    <!-- index 425 -->
    <ScalarVariable name="partial_computed_torque.omega_n[6]" valueReference="424" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="21.881870052333525"/>
    </ScalarVariable>
    <!-- index 426 -->
    <ScalarVariable name="partial_computed_torque.omega_n[7]" valueReference="425" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="24.922447031061477"/>
    </ScalarVariable>
    <!-- index 427 -->
    <ScalarVariable name="partial_computed_torque.zeta[1]" valueReference="426" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 428 -->
    <ScalarVariable name="partial_computed_torque.zeta[2]" valueReference="427" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 429 -->
    <ScalarVariable name="partial_computed_torque.zeta[3]" valueReference="428" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 430 -->
    <ScalarVariable name="partial_computed_torque.zeta[4]" valueReference="429" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 431 -->
    <ScalarVariable name="partial_computed_torque.zeta[5]" valueReference="430" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 432 -->
    <ScalarVariable name="partial_computed_torque.zeta[6]" valueReference="431" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 433 -->
    <ScalarVariable name="partial_computed_torque.zeta[7]" valueReference="432" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 434 -->
    <ScalarVariable name="partial_computed_torque.Kp[1]" valueReference="433" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="198.40557476619767"/>
    </ScalarVariable>
    <!-- index 435 -->
    <ScalarVariable name="partial_computed_torque.Kp[2]" valueReference="434" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="827.5270364815484"/>
    </ScalarVariable>
    <!-- index 436 -->
    <ScalarVariable name="partial_computed_torque.Kp[3]" valueReference="435" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="99.82767974456497"/>
    </ScalarVariable>
    <!-- index 437 -->
    <ScalarVariable name="partial_computed_torque.Kp[4]" valueReference="436" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="317.2521250993844"/>
    </ScalarVariable>
    <!-- index 438 -->
    <ScalarVariable name="partial_computed_torque.Kp[5]" valueReference="437" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="22.90279413824643"/>
    </ScalarVariable>
    <!-- index 439 -->
    <ScalarVariable name="partial_computed_torque.Kp[6]" valueReference="438" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="25.847700500808802"/>
    </ScalarVariable>
    <!-- index 440 -->
    <ScalarVariable name="partial_computed_torque.Kp[7]" valueReference="439" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="4.151716389689963"/>
    </ScalarVariable>
    <!-- index 441 -->
    <ScalarVariable name="partial_computed_torque.Kd[1]" valueReference="440" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="35.431237916117766"/>
    </ScalarVariable>
    <!-- index 442 -->
    <ScalarVariable name="partial_computed_torque.Kd[2]" valueReference="441" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="82.16477639344306"/>
    </ScalarVariable>
    <!-- index 443 -->
    <ScalarVariable name="partial_computed_torque.Kd[3]" valueReference="442" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="18.1916051085592"/>
    </ScalarVariable>
    <!-- index 444 -->
    <ScalarVariable name="partial_computed_torque.Kd[4]" valueReference="443" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="33.826429421331724"/>
    </ScalarVariable>
    <!-- index 445 -->
    <ScalarVariable name="partial_computed_torque.Kd[5]" valueReference="444" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.965095045868932"/>
    </ScalarVariable>
    <!-- index 446 -->
    <ScalarVariable name="partial_computed_torque.Kd[6]" valueReference="445" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="2.362476373270698"/>
    </ScalarVariable>
    <!-- index 447 -->
    <ScalarVariable name="partial_computed_torque.Kd[7]" valueReference="446" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="0.3331708467082365"/>
    </ScalarVariable>
    <!-- index 448 -->
    <ScalarVariable name="feedforward_computed_torque.omega_n[1]" valueReference="447" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="11.199471790170923"/>
    </ScalarVariable>
    <!-- index 449 -->
    <ScalarVariable name="feedforward_computed_torque.omega_n[2]" valueReference="448" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="20.14310931776812"/>
    </ScalarVariable>
    <!-- index 450 -->
    <ScalarVariable name="feedforward_computed_torque.omega_n[3]" valueReference="449" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="10.975137064468903"/>
    </ScalarVariable>
    <!-- index 451 -->
    <ScalarVariable name="feedforward_computed_torque.omega_n[4]" valueReference="450" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="18.75764782311419"/>
    </ScalarVariable>
    <!-- index 452 -->
    <ScalarVariable name="feedforward_computed_torque.omega_n[5]" valueReference="451" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="23.309604475766413"/>
    </ScalarVariable>
    <!-- index 453 -->
    <ScalarVariable name="feedforward_computed_torque.omega_n[6]" valueReference="452" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="21.881870052333525"/>
    </ScalarVariable>
    <!-- index 454 -->
    <ScalarVariable name="feedforward_computed_torque.omega_n[7]" valueReference="453" description="natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="24.922447031061477"/>
    </ScalarVariable>
    <!-- index 455 -->
    <ScalarVariable name="feedforward_computed_torque.zeta[1]" valueReference="454" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 456 -->
    <ScalarVariable name="feedforward_computed_torque.zeta[2]" valueReference="455" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 457 -->
    <ScalarVariable name="feedforward_computed_torque.zeta[3]" valueReference="456" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 458 -->
    <ScalarVariable name="feedforward_computed_torque.zeta[4]" valueReference="457" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 459 -->
    <ScalarVariable name="feedforward_computed_torque.zeta[5]" valueReference="458" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 460 -->
    <ScalarVariable name="feedforward_computed_torque.zeta[6]" valueReference="459" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 461 -->
    <ScalarVariable name="feedforward_computed_torque.zeta[7]" valueReference="460" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 462 -->
    <ScalarVariable name="feedforward_computed_torque.Kp[1]" valueReference="461" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="198.40557476619767"/>
    </ScalarVariable>
    <!-- index 463 -->
    <ScalarVariable name="feedforward_computed_torque.Kp[2]" valueReference="462" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="827.5270364815484"/>
    </ScalarVariable>
    <!-- index 464 -->
    <ScalarVariable name="feedforward_computed_torque.Kp[3]" valueReference="463" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="99.82767974456497"/>
    </ScalarVariable>
    <!-- index 465 -->
    <ScalarVariable name="feedforward_computed_torque.Kp[4]" valueReference="464" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="317.2521250993844"/>
    </ScalarVariable>
    <!-- index 466 -->
    <ScalarVariable name="feedforward_computed_torque.Kp[5]" valueReference="465" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="22.90279413824643"/>
    </ScalarVariable>
    <!-- index 467 -->
    <ScalarVariable name="feedforward_computed_torque.Kp[6]" valueReference="466" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="25.847700500808802"/>
    </ScalarVariable>
    <!-- index 468 -->
    <ScalarVariable name="feedforward_computed_torque.Kp[7]" valueReference="467" description="position gain K_P (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="4.151716389689963"/>
    </ScalarVariable>
    <!-- index 469 -->
    <ScalarVariable name="feedforward_computed_torque.Kd[1]" valueReference="468" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="35.431237916117766"/>
    </ScalarVariable>
    <!-- index 470 -->
    <ScalarVariable name="feedforward_computed_torque.Kd[2]" valueReference="469" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="82.16477639344306"/>
    </ScalarVariable>
    <!-- index 471 -->
    <ScalarVariable name="feedforward_computed_torque.Kd[3]" valueReference="470" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="18.1916051085592"/>
    </ScalarVariable>
    <!-- index 472 -->
    <ScalarVariable name="feedforward_computed_torque.Kd[4]" valueReference="471" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="33.826429421331724"/>
    </ScalarVariable>
    <!-- index 473 -->
    <ScalarVariable name="feedforward_computed_torque.Kd[5]" valueReference="472" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.965095045868932"/>
    </ScalarVariable>
    <!-- index 474 -->
    <ScalarVariable name="feedforward_computed_torque.Kd[6]" valueReference="473" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="2.362476373270698"/>
    </ScalarVariable>
    <!-- index 475 -->
    <ScalarVariable name="feedforward_computed_torque.Kd[7]" valueReference="474" description="damping gain K_D (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="0.3331708467082365"/>
    </ScalarVariable>
    <!-- index 476 -->
    <ScalarVariable name="feedforward_computed_torque.table_tolerance" valueReference="475" description="largest difference (rad, rad/s, rad/s2) between the reference and the known trajectory&apos;s for the table to be used (default 1e-9) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1e-9"/>
    </ScalarVariable>
    <!-- index 477 -->
    <ScalarVariable name="task_space_pd.omega_n" valueReference="476" description="natural frequency from which the gains derive (default: the sampled-stability bound, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 478 -->
    <ScalarVariable name="task_space_pd.zeta" valueReference="477" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 479 -->
    <ScalarVariable name="task_space_pd.Kp" valueReference="478" description="position stiffness K_P (default λ̄_p ω², λ̄_p the effective tip mass) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.0" start="3133.0941690421178"/>
    </ScalarVariable>
    <!-- index 480 -->
    <ScalarVariable name="task_space_pd.Kd" valueReference="479" description="position damping K_D (default 2 ζ ω λ̄_p) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="250.64753352336942"/>
    </ScalarVariable>
    <!-- index 481 -->
    <ScalarVariable name="task_space_pd.Kp_o" valueReference="480" description="orientation stiffness (default λ̄_o ω²) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 482 -->
    <ScalarVariable name="task_space_pd.Kd_o" valueReference="481" description="orientation damping (default 2 ζ ω λ̄_o) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 483 -->
    <ScalarVariable name="task_space_pd.Kp_null[1]" valueReference="482" description="posture stiffness K_P0 (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="3.870338230147245"/>
    </ScalarVariable>
    <!-- index 484 -->
    <ScalarVariable name="task_space_pd.Kp_null[2]" valueReference="483" description="posture stiffness K_P0 (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="174.70653885438693"/>
    </ScalarVariable>
    <!-- index 485 -->
    <ScalarVariable name="task_space_pd.Kp_null[3]" valueReference="484" description="posture stiffness K_P0 (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="2.1344790404523564"/>
    </ScalarVariable>
    <!-- index 486 -->
    <ScalarVariable name="task_space_pd.Kp_null[4]" valueReference="485" description="posture stiffness K_P0 (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="32.593892611314615"/>
    </ScalarVariable>
    <!-- index 487 -->
    <ScalarVariable name="task_space_pd.Kp_null[5]" valueReference="486" description="posture stiffness K_P0 (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="12.010167223436701"/>
    </ScalarVariable>
    <!-- index 488 -->
    <ScalarVariable name="task_space_pd.Kp_null[6]" valueReference="487" description="posture stiffness K_P0 (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="7.457996483647859"/>
    </ScalarVariable>
    <!-- index 489 -->
    <ScalarVariable name="task_space_pd.Kp_null[7]" valueReference="488" description="posture stiffness K_P0 (default M̄ ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="3.4022474105911966"/>
    </ScalarVariable>
    <!-- index 490 -->
    <ScalarVariable name="task_space_pd.Kd_null[1]" valueReference="489" description="posture damping K_D0 (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="4.948617091520923"/>
    </ScalarVariable>
    <!-- index 491 -->
    <ScalarVariable name="task_space_pd.Kd_null[2]" valueReference="490" description="posture damping K_D0 (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="37.752799517069455"/>
    </ScalarVariable>
    <!-- index 492 -->
    <ScalarVariable name="task_space_pd.Kd_null[3]" valueReference="491" description="posture damping K_D0 (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="2.660060282864575"/>
    </ScalarVariable>
    <!-- index 493 -->
    <ScalarVariable name="task_space_pd.Kd_null[4]" valueReference="492" description="posture damping K_D0 (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="10.842314562529932"/>
    </ScalarVariable>
    <!-- index 494 -->
    <ScalarVariable name="task_space_pd.Kd_null[5]" valueReference="493" description="posture damping K_D0 (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.4230293359284203"/>
    </ScalarVariable>
    <!-- index 495 -->
    <ScalarVariable name="task_space_pd.Kd_null[6]" valueReference="494" description="posture damping K_D0 (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.2690174809100516"/>
    </ScalarVariable>
    <!-- index 496 -->
    <ScalarVariable name="task_space_pd.Kd_null[7]" valueReference="495" description="posture damping K_D0 (default 2 ζ ω M̄) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="0.30160330716324574"/>
    </ScalarVariable>
    <!-- index 497 -->
    <ScalarVariable name="task_space_pd.velocity_reference" valueReference="496" description="damp ẋ_d − ẋ_e instead of −ẋ_e (default true; equal for a constant x_d) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 498 -->
    <ScalarVariable name="task_space_pd.orientation" valueReference="497" description="track position and orientation (6 task rows, quaternion error) instead of position only (3 rows; default false) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 499 -->
    <ScalarVariable name="task_space_pd.posture" valueReference="498" description="null-space posture task toward the configuration at activation when n ≠ m (default true) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 500 -->
    <ScalarVariable name="task_space_pd.lambda_max" valueReference="499" description="DLS damping at a singularity, units of J (default 0.1 × RMS singular value of J over sampled configurations) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.054890085567007675"/>
    </ScalarVariable>
    <!-- index 501 -->
    <ScalarVariable name="task_space_pd.w_0" valueReference="500" description="manipulability √det(G) below which DLS damping starts (default 0.1 × its sampled mean) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.00550453396105554"/>
    </ScalarVariable>
    <!-- index 502 -->
    <ScalarVariable name="task_space_id.omega_n" valueReference="501" description="natural frequency of the task error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 503 -->
    <ScalarVariable name="task_space_id.zeta" valueReference="502" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 504 -->
    <ScalarVariable name="task_space_id.Kp" valueReference="503" description="task position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 505 -->
    <ScalarVariable name="task_space_id.Kd" valueReference="504" description="task velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 506 -->
    <ScalarVariable name="task_space_id.Kp_null[1]" valueReference="505" description="posture gain K_P0 (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 507 -->
    <ScalarVariable name="task_space_id.Kp_null[2]" valueReference="506" description="posture gain K_P0 (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 508 -->
    <ScalarVariable name="task_space_id.Kp_null[3]" valueReference="507" description="posture gain K_P0 (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 509 -->
    <ScalarVariable name="task_space_id.Kp_null[4]" valueReference="508" description="posture gain K_P0 (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 510 -->
    <ScalarVariable name="task_space_id.Kp_null[5]" valueReference="509" description="posture gain K_P0 (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 511 -->
    <ScalarVariable name="task_space_id.Kp_null[6]" valueReference="510" description="posture gain K_P0 (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 512 -->
    <ScalarVariable name="task_space_id.Kp_null[7]" valueReference="511" description="posture gain K_P0 (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 513 -->
    <ScalarVariable name="task_space_id.Kd_null[1]" valueReference="512" description="posture damping K_D0 (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 514 -->
    <ScalarVariable name="task_space_id.Kd_null[2]" valueReference="513" description="posture damping K_D0 (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 515 -->
    <ScalarVariable name="task_space_id.Kd_null[3]" valueReference="514" description="posture damping K_D0 (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 516 -->
    <ScalarVariable name="task_space_id.Kd_null[4]" valueReference="515" description="posture damping K_D0 (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 517 -->
    <ScalarVariable name="task_space_id.Kd_null[5]" valueReference="516" description="posture damping K_D0 (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 518 -->
    <ScalarVariable name="task_space_id.Kd_null[6]" valueReference="517" description="posture damping K_D0 (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 519 -->
    <ScalarVariable name="task_space_id.Kd_null[7]" valueReference="518" description="posture damping K_D0 (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 520 -->
    <ScalarVariable name="task_space_id.orientation" valueReference="519" description="track position and orientation (6 task rows, quaternion error) instead of position only (3 rows; default false) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 521 -->
    <ScalarVariable name="task_space_id.posture" valueReference="520" description="null-space posture task toward the configuration at activation when n ≠ m (default true) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 522 -->
    <ScalarVariable name="task_space_id.lambda_max" valueReference="521" description="DLS damping at a singularity, units of J (default 0.1 × RMS singular value of J over sampled configurations) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.054890085567007675"/>
    </ScalarVariable>
    <!-- index 523 -->
    <ScalarVariable name="task_space_id.w_0" valueReference="522" description="manipulability √det(G) below which DLS damping starts (default 0.1 × its sampled mean) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.00550453396105554"/>
    </ScalarVariable>
    <!-- index 524 -->
    <ScalarVariable name="sliding_mode.omega_n[1]" valueReference="523" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 525 -->
    <ScalarVariable name="sliding_mode.omega_n[2]" valueReference="524" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 526 -->
    <ScalarVariable name="sliding_mode.omega_n[3]" valueReference="525" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 527 -->
    <ScalarVariable name="sliding_mode.omega_n[4]" valueReference="526" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 528 -->
    <ScalarVariable name="sliding_mode.omega_n[5]" valueReference="527" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 529 -->
    <ScalarVariable name="sliding_mode.omega_n[6]" valueReference="528" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 530 -->
    <ScalarVariable name="sliding_mode.omega_n[7]" valueReference="529" description="natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 531 -->
    <ScalarVariable name="sliding_mode.zeta[1]" valueReference="530" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 532 -->
    <ScalarVariable name="sliding_mode.zeta[2]" valueReference="531" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 533 -->
    <ScalarVariable name="sliding_mode.zeta[3]" valueReference="532" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 534 -->
    <ScalarVariable name="sliding_mode.zeta[4]" valueReference="533" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 535 -->
    <ScalarVariable name="sliding_mode.zeta[5]" valueReference="534" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 536 -->
    <ScalarVariable name="sliding_mode.zeta[6]" valueReference="535" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 537 -->
    <ScalarVariable name="sliding_mode.zeta[7]" valueReference="536" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 538 -->
    <ScalarVariable name="sliding_mode.Kp[1]" valueReference="537" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 539 -->
    <ScalarVariable name="sliding_mode.Kp[2]" valueReference="538" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 540 -->
    <ScalarVariable name="sliding_mode.Kp[3]" valueReference="539" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 541 -->
    <ScalarVariable name="sliding_mode.Kp[4]" valueReference="540" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 542 -->
    <ScalarVariable name="sliding_mode.Kp[5]" valueReference="541" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 543 -->
    <ScalarVariable name="sliding_mode.Kp[6]" valueReference="542" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 544 -->
    <ScalarVariable name="sliding_mode.Kp[7]" valueReference="543" description="position gain K_P (default ω²) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="625.0"/>
    </ScalarVariable>
    <!-- index 545 -->
    <ScalarVariable name="sliding_mode.Kd[1]" valueReference="544" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 546 -->
    <ScalarVariable name="sliding_mode.Kd[2]" valueReference="545" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 547 -->
    <ScalarVariable name="sliding_mode.Kd[3]" valueReference="546" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 548 -->
    <ScalarVariable name="sliding_mode.Kd[4]" valueReference="547" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 549 -->
    <ScalarVariable name="sliding_mode.Kd[5]" valueReference="548" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 550 -->
    <ScalarVariable name="sliding_mode.Kd[6]" valueReference="549" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 551 -->
    <ScalarVariable name="sliding_mode.Kd[7]" valueReference="550" description="velocity gain K_D (default 2 ζ ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 552 -->
    <ScalarVariable name="sliding_mode.rho_0" valueReference="551" description="constant part of the uncertainty bound ρ (default 0.25 max_q ‖M̂⁻¹ĝ‖) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.0" start="14.811758935085804"/>
    </ScalarVariable>
    <!-- index 553 -->
    <ScalarVariable name="sliding_mode.rho_1" valueReference="552" description="ρ per unit of ‖ξ‖, ξ = [q̃; q̃̇] (rad/s² per rad; default 0) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 554 -->
    <ScalarVariable name="sliding_mode.rho_2" valueReference="553" description="ρ per unit of ‖ξ‖² (default 0) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/(rad.s2)" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 555 -->
    <ScalarVariable name="sliding_mode.epsilon" valueReference="554" description="boundary-layer width on ‖z‖ (default 4 T ρ₀ max Q₂₂: T ρ₀ Q₂₂/ε = 0.25) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.0011849407148068643"/>
    </ScalarVariable>
    <!-- index 556 -->
    <ScalarVariable name="sliding_mode.P" valueReference="555" description="P of H̃ᵀQ + QH̃ = −P: &quot;scaled&quot; = blockdiag(K_P, I) (default), &quot;identity&quot; [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rmc.P" start="1"/>
    </ScalarVariable>
    <!-- index 557 -->
    <ScalarVariable name="adaptive.omega_n[1]" valueReference="556" description="natural frequency from which K_D and Λ derive (default: as computed torque&apos;s, from the sample time, ≤ 25 rad/s; with Kd set: from the coupling bound) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 558 -->
    <ScalarVariable name="adaptive.omega_n[2]" valueReference="557" description="natural frequency from which K_D and Λ derive (default: as computed torque&apos;s, from the sample time, ≤ 25 rad/s; with Kd set: from the coupling bound) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 559 -->
    <ScalarVariable name="adaptive.omega_n[3]" valueReference="558" description="natural frequency from which K_D and Λ derive (default: as computed torque&apos;s, from the sample time, ≤ 25 rad/s; with Kd set: from the coupling bound) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 560 -->
    <ScalarVariable name="adaptive.omega_n[4]" valueReference="559" description="natural frequency from which K_D and Λ derive (default: as computed torque&apos;s, from the sample time, ≤ 25 rad/s; with Kd set: from the coupling bound) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 561 -->
    <ScalarVariable name="adaptive.omega_n[5]" valueReference="560" description="natural frequency from which K_D and Λ derive (default: as computed torque&apos;s, from the sample time, ≤ 25 rad/s; with Kd set: from the coupling bound) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 562 -->
    <ScalarVariable name="adaptive.omega_n[6]" valueReference="561" description="natural frequency from which K_D and Λ derive (default: as computed torque&apos;s, from the sample time, ≤ 25 rad/s; with Kd set: from the coupling bound) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 563 -->
    <ScalarVariable name="adaptive.omega_n[7]" valueReference="562" description="natural frequency from which K_D and Λ derive (default: as computed torque&apos;s, from the sample time, ≤ 25 rad/s; with Kd set: from the coupling bound) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 564 -->
    <ScalarVariable name="adaptive.zeta[1]" valueReference="563" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 565 -->
    <ScalarVariable name="adaptive.zeta[2]" valueReference="564" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 566 -->
    <ScalarVariable name="adaptive.zeta[3]" valueReference="565" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 567 -->
    <ScalarVariable name="adaptive.zeta[4]" valueReference="566" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 568 -->
    <ScalarVariable name="adaptive.zeta[5]" valueReference="567" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 569 -->
    <ScalarVariable name="adaptive.zeta[6]" valueReference="568" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 570 -->
    <ScalarVariable name="adaptive.zeta[7]" valueReference="569" description="damping ratio (default 1) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 571 -->
    <ScalarVariable name="adaptive.Kd[1]" valueReference="570" description="a constant diagonal K_D instead of the model damping K_D(q) = B^½ M̂(q) B^½, B = diag(2ζω) (default: unset) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 572 -->
    <ScalarVariable name="adaptive.Kd[2]" valueReference="571" description="a constant diagonal K_D instead of the model damping K_D(q) = B^½ M̂(q) B^½, B = diag(2ζω) (default: unset) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 573 -->
    <ScalarVariable name="adaptive.Kd[3]" valueReference="572" description="a constant diagonal K_D instead of the model damping K_D(q) = B^½ M̂(q) B^½, B = diag(2ζω) (default: unset) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 574 -->
    <ScalarVariable name="adaptive.Kd[4]" valueReference="573" description="a constant diagonal K_D instead of the model damping K_D(q) = B^½ M̂(q) B^½, B = diag(2ζω) (default: unset) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 575 -->
    <ScalarVariable name="adaptive.Kd[5]" valueReference="574" description="a constant diagonal K_D instead of the model damping K_D(q) = B^½ M̂(q) B^½, B = diag(2ζω) (default: unset) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 576 -->
    <ScalarVariable name="adaptive.Kd[6]" valueReference="575" description="a constant diagonal K_D instead of the model damping K_D(q) = B^½ M̂(q) B^½, B = diag(2ζω) (default: unset) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 577 -->
    <ScalarVariable name="adaptive.Kd[7]" valueReference="576" description="a constant diagonal K_D instead of the model damping K_D(q) = B^½ M̂(q) B^½, B = diag(2ζω) (default: unset) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 578 -->
    <ScalarVariable name="adaptive.Lambda[1]" valueReference="577" description="Λ of s = q̃̇ + Λ q̃ (default ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 579 -->
    <ScalarVariable name="adaptive.Lambda[2]" valueReference="578" description="Λ of s = q̃̇ + Λ q̃ (default ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 580 -->
    <ScalarVariable name="adaptive.Lambda[3]" valueReference="579" description="Λ of s = q̃̇ + Λ q̃ (default ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 581 -->
    <ScalarVariable name="adaptive.Lambda[4]" valueReference="580" description="Λ of s = q̃̇ + Λ q̃ (default ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 582 -->
    <ScalarVariable name="adaptive.Lambda[5]" valueReference="581" description="Λ of s = q̃̇ + Λ q̃ (default ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 583 -->
    <ScalarVariable name="adaptive.Lambda[6]" valueReference="582" description="Λ of s = q̃̇ + Λ q̃ (default ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 584 -->
    <ScalarVariable name="adaptive.Lambda[7]" valueReference="583" description="Λ of s = q̃̇ + Λ q̃ (default ω) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- index 585 -->
    <ScalarVariable name="adaptive.adaptation_ratio" valueReference="584" description="fastest quasi-static parameter mode over the s-loop bandwidth 2ζω, sets gamma (default 0.5) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 586 -->
    <ScalarVariable name="adaptive.gamma" valueReference="585" description="scalar of K_π⁻¹ = gamma diag(σ²/(c + δ max c)) (default from adaptation_ratio) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/J" min="0.0" start="0.017425880383831166"/>
    </ScalarVariable>
    <!-- index 587 -->
    <ScalarVariable name="adaptive.K_pi" valueReference="586" description="uniform K_π = K_pi I instead of the scaled default (mixed units) [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 588 -->
    <ScalarVariable name="adaptive.friction_columns" valueReference="587" description="estimate viscous and Coulomb friction (default: on when the controller&apos;s model has friction) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 589 -->
    <ScalarVariable name="adaptive.armature_columns" valueReference="588" description="estimate the armatures (default true) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 590 -->
    <ScalarVariable name="adaptive.projection" valueReference="589" description="project π̂ onto physically consistent values after each update (default true) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 591 -->
    <ScalarVariable name="adaptive.friction_velocity" valueReference="590" description="the velocity whose sign the Coulomb column F_c σ(·) takes: q̇_d (default; no chatter at rest) or the law&apos;s velocity (the textbook regressor) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rmc.friction_velocity" start="1"/>
    </ScalarVariable>
    <!-- index 592 -->
    <ScalarVariable name="adaptive.leakage" valueReference="591" description="switching σ-modification: π̂ leaks toward the model&apos;s π₀ at this rate where |π̂_j − π₀_j| &gt; leakage_bound σ_j (default 1; 0: off) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 593 -->
    <ScalarVariable name="adaptive.leakage_bound" valueReference="592" description="M₀ of the switching σ-modification, in parameter scales σ_j (default 3) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 594 -->
    <ScalarVariable name="adaptive.rho" valueReference="593" description="robust term ρ K_D s / max(‖s‖, φ) (default 0.05; 0: off) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 595 -->
    <ScalarVariable name="adaptive.phi" valueReference="594" description="boundary layer φ of the robust term (default 0.05) [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="0.05"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="55" dependencies="" dependenciesKind=""/>
      <Unknown index="56" dependencies="" dependenciesKind=""/>
      <Unknown index="57" dependencies="" dependenciesKind=""/>
      <Unknown index="58" dependencies="" dependenciesKind=""/>
      <Unknown index="59" dependencies="" dependenciesKind=""/>
      <Unknown index="60" dependencies="" dependenciesKind=""/>
      <Unknown index="61" dependencies="" dependenciesKind=""/>
      <Unknown index="62" dependencies="" dependenciesKind=""/>
      <Unknown index="63" dependencies="" dependenciesKind=""/>
      <Unknown index="64" dependencies="" dependenciesKind=""/>
      <Unknown index="65" dependencies="" dependenciesKind=""/>
      <Unknown index="66" dependencies="" dependenciesKind=""/>
      <Unknown index="67" dependencies="" dependenciesKind=""/>
      <Unknown index="68" dependencies="" dependenciesKind=""/>
      <Unknown index="69" dependencies="" dependenciesKind=""/>
      <Unknown index="70" dependencies="" dependenciesKind=""/>
      <Unknown index="71" dependencies="" dependenciesKind=""/>
      <Unknown index="72" dependencies="" dependenciesKind=""/>
      <Unknown index="73" dependencies="" dependenciesKind=""/>
      <Unknown index="74" dependencies="" dependenciesKind=""/>
      <Unknown index="75" dependencies="" dependenciesKind=""/>
      <Unknown index="76" dependencies="" dependenciesKind=""/>
      <Unknown index="77" dependencies="" dependenciesKind=""/>
      <Unknown index="78" dependencies="" dependenciesKind=""/>
      <Unknown index="79" dependencies="" dependenciesKind=""/>
      <Unknown index="80" dependencies="" dependenciesKind=""/>
      <Unknown index="81" dependencies="" dependenciesKind=""/>
      <Unknown index="82" dependencies="" dependenciesKind=""/>
      <Unknown index="83" dependencies="" dependenciesKind=""/>
      <Unknown index="84" dependencies="" dependenciesKind=""/>
      <Unknown index="85" dependencies="" dependenciesKind=""/>
      <Unknown index="86" dependencies="" dependenciesKind=""/>
      <Unknown index="87" dependencies="" dependenciesKind=""/>
      <Unknown index="88" dependencies="" dependenciesKind=""/>
      <Unknown index="89" dependencies="" dependenciesKind=""/>
      <Unknown index="90" dependencies="" dependenciesKind=""/>
      <Unknown index="91" dependencies="" dependenciesKind=""/>
      <Unknown index="92" dependencies="" dependenciesKind=""/>
      <Unknown index="93" dependencies="" dependenciesKind=""/>
      <Unknown index="94" dependencies="" dependenciesKind=""/>
      <Unknown index="95" dependencies="" dependenciesKind=""/>
      <Unknown index="96" dependencies="" dependenciesKind=""/>
      <Unknown index="97" dependencies="" dependenciesKind=""/>
      <Unknown index="98" dependencies="" dependenciesKind=""/>
      <Unknown index="99" dependencies="" dependenciesKind=""/>
      <Unknown index="100" dependencies="" dependenciesKind=""/>
      <Unknown index="101" dependencies="" dependenciesKind=""/>
      <Unknown index="102" dependencies="" dependenciesKind=""/>
      <Unknown index="103" dependencies="" dependenciesKind=""/>
      <Unknown index="104" dependencies="" dependenciesKind=""/>
      <Unknown index="105" dependencies="" dependenciesKind=""/>
      <Unknown index="106" dependencies="" dependenciesKind=""/>
      <Unknown index="107" dependencies="" dependenciesKind=""/>
      <Unknown index="108" dependencies="" dependenciesKind=""/>
      <Unknown index="109" dependencies="" dependenciesKind=""/>
      <Unknown index="110" dependencies="" dependenciesKind=""/>
      <Unknown index="111" dependencies="" dependenciesKind=""/>
      <Unknown index="112" dependencies="" dependenciesKind=""/>
      <Unknown index="113" dependencies="" dependenciesKind=""/>
      <Unknown index="114" dependencies="" dependenciesKind=""/>
      <Unknown index="115" dependencies="" dependenciesKind=""/>
      <Unknown index="116" dependencies="" dependenciesKind=""/>
      <Unknown index="117" dependencies="" dependenciesKind=""/>
      <Unknown index="118" dependencies="" dependenciesKind=""/>
      <Unknown index="119" dependencies="" dependenciesKind=""/>
      <Unknown index="120" dependencies="" dependenciesKind=""/>
      <Unknown index="121" dependencies="" dependenciesKind=""/>
      <Unknown index="122" dependencies="" dependenciesKind=""/>
      <Unknown index="123" dependencies="" dependenciesKind=""/>
      <Unknown index="124" dependencies="" dependenciesKind=""/>
      <Unknown index="125" dependencies="" dependenciesKind=""/>
      <Unknown index="126" dependencies="" dependenciesKind=""/>
      <Unknown index="127" dependencies="" dependenciesKind=""/>
      <Unknown index="128" dependencies="" dependenciesKind=""/>
      <Unknown index="129" dependencies="" dependenciesKind=""/>
      <Unknown index="130" dependencies="" dependenciesKind=""/>
      <Unknown index="131" dependencies="" dependenciesKind=""/>
      <Unknown index="132" dependencies="" dependenciesKind=""/>
      <Unknown index="133" dependencies="" dependenciesKind=""/>
      <Unknown index="134" dependencies="" dependenciesKind=""/>
      <Unknown index="135" dependencies="" dependenciesKind=""/>
      <Unknown index="136" dependencies="" dependenciesKind=""/>
      <Unknown index="137" dependencies="" dependenciesKind=""/>
      <Unknown index="138" dependencies="" dependenciesKind=""/>
      <Unknown index="139" dependencies="" dependenciesKind=""/>
      <Unknown index="140" dependencies="" dependenciesKind=""/>
      <Unknown index="141" dependencies="" dependenciesKind=""/>
      <Unknown index="142" dependencies="" dependenciesKind=""/>
      <Unknown index="143" dependencies="" dependenciesKind=""/>
      <Unknown index="144" dependencies="" dependenciesKind=""/>
      <Unknown index="145" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55" dependencies="" dependenciesKind=""/>
      <Unknown index="56" dependencies="" dependenciesKind=""/>
      <Unknown index="57" dependencies="" dependenciesKind=""/>
      <Unknown index="58" dependencies="" dependenciesKind=""/>
      <Unknown index="59" dependencies="" dependenciesKind=""/>
      <Unknown index="60" dependencies="" dependenciesKind=""/>
      <Unknown index="61" dependencies="" dependenciesKind=""/>
      <Unknown index="62" dependencies="" dependenciesKind=""/>
      <Unknown index="63" dependencies="" dependenciesKind=""/>
      <Unknown index="64" dependencies="" dependenciesKind=""/>
      <Unknown index="65" dependencies="" dependenciesKind=""/>
      <Unknown index="66" dependencies="" dependenciesKind=""/>
      <Unknown index="67" dependencies="" dependenciesKind=""/>
      <Unknown index="68" dependencies="" dependenciesKind=""/>
      <Unknown index="69" dependencies="" dependenciesKind=""/>
      <Unknown index="70" dependencies="" dependenciesKind=""/>
      <Unknown index="71" dependencies="" dependenciesKind=""/>
      <Unknown index="72" dependencies="" dependenciesKind=""/>
      <Unknown index="73" dependencies="" dependenciesKind=""/>
      <Unknown index="74" dependencies="" dependenciesKind=""/>
      <Unknown index="75" dependencies="" dependenciesKind=""/>
      <Unknown index="76" dependencies="" dependenciesKind=""/>
      <Unknown index="77" dependencies="" dependenciesKind=""/>
      <Unknown index="78" dependencies="" dependenciesKind=""/>
      <Unknown index="79" dependencies="" dependenciesKind=""/>
      <Unknown index="80" dependencies="" dependenciesKind=""/>
      <Unknown index="81" dependencies="" dependenciesKind=""/>
      <Unknown index="82" dependencies="" dependenciesKind=""/>
      <Unknown index="83" dependencies="" dependenciesKind=""/>
      <Unknown index="84" dependencies="" dependenciesKind=""/>
      <Unknown index="85" dependencies="" dependenciesKind=""/>
      <Unknown index="86" dependencies="" dependenciesKind=""/>
      <Unknown index="87" dependencies="" dependenciesKind=""/>
      <Unknown index="88" dependencies="" dependenciesKind=""/>
      <Unknown index="89" dependencies="" dependenciesKind=""/>
      <Unknown index="90" dependencies="" dependenciesKind=""/>
      <Unknown index="91" dependencies="" dependenciesKind=""/>
      <Unknown index="92" dependencies="" dependenciesKind=""/>
      <Unknown index="93" dependencies="" dependenciesKind=""/>
      <Unknown index="94" dependencies="" dependenciesKind=""/>
      <Unknown index="95" dependencies="" dependenciesKind=""/>
      <Unknown index="96" dependencies="" dependenciesKind=""/>
      <Unknown index="97" dependencies="" dependenciesKind=""/>
      <Unknown index="98" dependencies="" dependenciesKind=""/>
      <Unknown index="99" dependencies="" dependenciesKind=""/>
      <Unknown index="100" dependencies="" dependenciesKind=""/>
      <Unknown index="101" dependencies="" dependenciesKind=""/>
      <Unknown index="102" dependencies="" dependenciesKind=""/>
      <Unknown index="103" dependencies="" dependenciesKind=""/>
      <Unknown index="104" dependencies="" dependenciesKind=""/>
      <Unknown index="105" dependencies="" dependenciesKind=""/>
      <Unknown index="106" dependencies="" dependenciesKind=""/>
      <Unknown index="107" dependencies="" dependenciesKind=""/>
      <Unknown index="108" dependencies="" dependenciesKind=""/>
      <Unknown index="109" dependencies="" dependenciesKind=""/>
      <Unknown index="110" dependencies="" dependenciesKind=""/>
      <Unknown index="111" dependencies="" dependenciesKind=""/>
      <Unknown index="112" dependencies="" dependenciesKind=""/>
      <Unknown index="113" dependencies="" dependenciesKind=""/>
      <Unknown index="114" dependencies="" dependenciesKind=""/>
      <Unknown index="115" dependencies="" dependenciesKind=""/>
      <Unknown index="116" dependencies="" dependenciesKind=""/>
      <Unknown index="117" dependencies="" dependenciesKind=""/>
      <Unknown index="118" dependencies="" dependenciesKind=""/>
      <Unknown index="119" dependencies="" dependenciesKind=""/>
      <Unknown index="120" dependencies="" dependenciesKind=""/>
      <Unknown index="121" dependencies="" dependenciesKind=""/>
      <Unknown index="122" dependencies="" dependenciesKind=""/>
      <Unknown index="123" dependencies="" dependenciesKind=""/>
      <Unknown index="124" dependencies="" dependenciesKind=""/>
      <Unknown index="125" dependencies="" dependenciesKind=""/>
      <Unknown index="126" dependencies="" dependenciesKind=""/>
      <Unknown index="127" dependencies="" dependenciesKind=""/>
      <Unknown index="128" dependencies="" dependenciesKind=""/>
      <Unknown index="129" dependencies="" dependenciesKind=""/>
      <Unknown index="130" dependencies="" dependenciesKind=""/>
      <Unknown index="131" dependencies="" dependenciesKind=""/>
      <Unknown index="132" dependencies="" dependenciesKind=""/>
      <Unknown index="133" dependencies="" dependenciesKind=""/>
      <Unknown index="134" dependencies="" dependenciesKind=""/>
      <Unknown index="135" dependencies="" dependenciesKind=""/>
      <Unknown index="136" dependencies="" dependenciesKind=""/>
      <Unknown index="137" dependencies="" dependenciesKind=""/>
      <Unknown index="138" dependencies="" dependenciesKind=""/>
      <Unknown index="139" dependencies="" dependenciesKind=""/>
      <Unknown index="140" dependencies="" dependenciesKind=""/>
      <Unknown index="141" dependencies="" dependenciesKind=""/>
      <Unknown index="142" dependencies="" dependenciesKind=""/>
      <Unknown index="143" dependencies="" dependenciesKind=""/>
      <Unknown index="144" dependencies="" dependenciesKind=""/>
      <Unknown index="145" dependencies="" dependenciesKind=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
