<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="rmc_plant_panda" guid="{bb779382-23e7-093d-feb7-c603e5481889}" description="rmc plant: the rigid-body (or elastic-joint) arm `panda` (7 joints), tau in, joint state and tip position out" generationTool="rmc 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="rmc_plant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </SimpleType>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m"/>
    </SimpleType>
    <SimpleType name="Mass">
      <Real quantity="Mass" unit="kg"/>
    </SimpleType>
    <SimpleType name="rmc.Integrator" description="integration scheme of the plant">
      <Enumeration>
        <Item name="rk4" value="1"/>
        <Item name="semi-implicit-euler" value="2"/>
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
    <ScalarVariable name="tau[1]" valueReference="0" description="torque (force) applied at joint 1 (panda_joint1)" causality="input" variability="continuous">
      <Real declaredType="Torque" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="tau[2]" valueReference="1" description="torque (force) applied at joint 2 (panda_joint2)" causality="input" variability="continuous">
      <Real declaredType="Torque" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="tau[3]" valueReference="2" description="torque (force) applied at joint 3 (panda_joint3)" causality="input" variability="continuous">
      <Real declaredType="Torque" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="tau[4]" valueReference="3" description="torque (force) applied at joint 4 (panda_joint4)" causality="input" variability="continuous">
      <Real declaredType="Torque" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="tau[5]" valueReference="4" description="torque (force) applied at joint 5 (panda_joint5)" causality="input" variability="continuous">
      <Real declaredType="Torque" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="tau[6]" valueReference="5" description="torque (force) applied at joint 6 (panda_joint6)" causality="input" variability="continuous">
      <Real declaredType="Torque" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="tau[7]" valueReference="6" description="torque (force) applied at joint 7 (panda_joint7)" causality="input" variability="continuous">
      <Real declaredType="Torque" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="q[1]" valueReference="7" description="position of joint 1 (panda_joint1), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="q[2]" valueReference="8" description="position of joint 2 (panda_joint2), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="q[3]" valueReference="9" description="position of joint 3 (panda_joint3), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="q[4]" valueReference="10" description="position of joint 4 (panda_joint4), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="q[5]" valueReference="11" description="position of joint 5 (panda_joint5), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="q[6]" valueReference="12" description="position of joint 6 (panda_joint6), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="q[7]" valueReference="13" description="position of joint 7 (panda_joint7), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="qd[1]" valueReference="14" description="velocity of joint 1 (panda_joint1), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="qd[2]" valueReference="15" description="velocity of joint 2 (panda_joint2), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="qd[3]" valueReference="16" description="velocity of joint 3 (panda_joint3), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="qd[4]" valueReference="17" description="velocity of joint 4 (panda_joint4), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="qd[5]" valueReference="18" description="velocity of joint 5 (panda_joint5), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="qd[6]" valueReference="19" description="velocity of joint 6 (panda_joint6), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="qd[7]" valueReference="20" description="velocity of joint 7 (panda_joint7), as measured (quantized when counts_per_rev &gt; 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="x_tip[1]" valueReference="21" description="x of the tip frame `panda_link7`&apos;s origin in the world frame (true state)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="x_tip[2]" valueReference="22" description="y of the tip frame `panda_link7`&apos;s origin in the world frame (true state)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="x_tip[3]" valueReference="23" description="z of the tip frame `panda_link7`&apos;s origin in the world frame (true state)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="q0[1]" valueReference="24" description="initial position of joint 1 (default: the default run&apos;s q_start)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" min="-2.8973" max="2.8973" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="q0[2]" valueReference="25" description="initial position of joint 2 (default: the default run&apos;s q_start)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" min="-1.7628" max="1.7628" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="q0[3]" valueReference="26" description="initial position of joint 3 (default: the default run&apos;s q_start)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" min="-2.8973" max="2.8973" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="q0[4]" valueReference="27" description="initial position of joint 4 (default: the default run&apos;s q_start)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" min="-3.0718" max="-0.0698" start="-0.2199"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="q0[5]" valueReference="28" description="initial position of joint 5 (default: the default run&apos;s q_start)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" min="-2.8973" max="2.8973" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="q0[6]" valueReference="29" description="initial position of joint 6 (default: the default run&apos;s q_start)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" min="-0.0175" max="3.7525" start="0.17099999999999999"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="q0[7]" valueReference="30" description="initial position of joint 7 (default: the default run&apos;s q_start)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" min="-2.8973" max="2.8973" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="qd0[1]" valueReference="31" description="initial velocity of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="qd0[2]" valueReference="32" description="initial velocity of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="qd0[3]" valueReference="33" description="initial velocity of joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="qd0[4]" valueReference="34" description="initial velocity of joint 4" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="qd0[5]" valueReference="35" description="initial velocity of joint 5" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="qd0[6]" valueReference="36" description="initial velocity of joint 6" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="qd0[7]" valueReference="37" description="initial velocity of joint 7" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="payload" valueReference="38" description="point mass rigidly attached at the tip link&apos;s origin, unknown to controllers" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Mass" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="friction" valueReference="39" description="scale of the model&apos;s joint friction (1: as in the model and robot file, 0: none)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="counts_per_rev" valueReference="40" description="encoder resolution in counts per joint revolution (per metre for prismatic joints; 0: ideal measurement)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="integrator" valueReference="41" description="integrator: rk4 (classical Runge–Kutta) or semi-implicit-euler" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rmc.Integrator" start="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="substeps" valueReference="42" description="integrator steps per chunk: fmi2DoStep(t, h) holds tau and integrates h in ⌈h / T_p⌉ equal chunks (T_p = 0.001 s, the DefaultExperiment stepSize), each in substeps steps (0: auto, the fewest that resolve the plant&apos;s fastest explicitly integrated mode at q0; joint damping and friction are implicit)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="limit_margin" valueReference="43" description="fmi2DoStep answers fmi2Discard (state kept at the last good chunk, Terminated) when a joint with finite position limits goes beyond them by more than this fraction of its range (0.1: 10 %)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="velocity_factor" valueReference="44" description="fmi2DoStep answers fmi2Discard when a joint with a finite velocity limit moves faster than this many times it (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="10.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies="" dependenciesKind=""/>
      <Unknown index="9" dependencies="" dependenciesKind=""/>
      <Unknown index="10" dependencies="" dependenciesKind=""/>
      <Unknown index="11" dependencies="" dependenciesKind=""/>
      <Unknown index="12" dependencies="" dependenciesKind=""/>
      <Unknown index="13" dependencies="" dependenciesKind=""/>
      <Unknown index="14" dependencies="" dependenciesKind=""/>
      <Unknown index="15" dependencies="" dependenciesKind=""/>
      <Unknown index="16" dependencies="" dependenciesKind=""/>
      <Unknown index="17" dependencies="" dependenciesKind=""/>
      <Unknown index="18" dependencies="" dependenciesKind=""/>
      <Unknown index="19" dependencies="" dependenciesKind=""/>
      <Unknown index="20" dependencies="" dependenciesKind=""/>
      <Unknown index="21" dependencies="" dependenciesKind=""/>
      <Unknown index="22" dependencies="" dependenciesKind=""/>
      <Unknown index="23" dependencies="" dependenciesKind=""/>
      <Unknown index="24" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies="25 41" dependenciesKind="dependent dependent"/>
      <Unknown index="9" dependencies="26 41" dependenciesKind="dependent dependent"/>
      <Unknown index="10" dependencies="27 41" dependenciesKind="dependent dependent"/>
      <Unknown index="11" dependencies="28 41" dependenciesKind="dependent dependent"/>
      <Unknown index="12" dependencies="29 41" dependenciesKind="dependent dependent"/>
      <Unknown index="13" dependencies="30 41" dependenciesKind="dependent dependent"/>
      <Unknown index="14" dependencies="31 41" dependenciesKind="dependent dependent"/>
      <Unknown index="15" dependencies="32" dependenciesKind="dependent"/>
      <Unknown index="16" dependencies="33" dependenciesKind="dependent"/>
      <Unknown index="17" dependencies="34" dependenciesKind="dependent"/>
      <Unknown index="18" dependencies="35" dependenciesKind="dependent"/>
      <Unknown index="19" dependencies="36" dependenciesKind="dependent"/>
      <Unknown index="20" dependencies="37" dependenciesKind="dependent"/>
      <Unknown index="21" dependencies="38" dependenciesKind="dependent"/>
      <Unknown index="22" dependencies="25 26 27 28 29 30 31" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="23" dependencies="25 26 27 28 29 30 31" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="24" dependencies="25 26 27 28 29 30 31" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
