"""One co-simulation FMU instance through fmpy.fmi2.FMU2Slave, with variables addressed by name.

`Slave(path)` extracts the FMU once per process (removed at exit), reads its modelDescription.xml and instantiates; `init(params)` runs
setupExperiment → parameters (by type: Real, Integer, Enumeration by item name or value, Boolean) →
enter/exitInitializationMode. Log messages from the FMU are kept in `messages` as (status, category, text).
"""

import atexit
import shutil
from ctypes import byref

import fmpy
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE
from fmpy.fmi2 import fmi2CallbackFreeMemoryTYPE, calloc, free, printLogMessage

try:
    from fmpy.logging import addLoggerProxy
except ImportError:  # pragma: no cover - fmpy without its logging proxy
    addLoggerProxy = None

# fmpy's logging proxy (fmpy/logging/logging.c) formats the variadic message in C and forwards it to ONE
# process-wide Python logger, `s_logger`, which every `addLoggerProxy` call overwrites. A per-instance
# Python logger installed there dangles once its instance is collected, and the next FMU that logs through
# fmpy's default callbacks (simulate_fmu) calls freed memory: a segmentation fault (seen in the suite after
# the FMUs began to log discards without debug logging). So one logger is installed, kept for the life of
# the process, and routes each message by the callbacks' componentEnvironment: a Slave's own list, or
# fmpy's printLogMessage for every other FMU (environment 0), as fmpy would print it.
_ROUTES = {}  # componentEnvironment (int) -> the Slave's messages list


def _dispatch(component, instance, status, category, message):
    messages = _ROUTES.get(component or 0)
    if messages is None:
        printLogMessage(component, instance, status, category, message)
    else:
        messages.append((status, category.decode("utf-8", "replace"), message.decode("utf-8", "replace")))


_DISPATCH = fmi2CallbackLoggerTYPE(_dispatch)  # alive for the process: the proxy's s_logger


class Slave:
    """An FMU2Slave with name lookup; `n` is the number of `tau[i]` (the arm's joints)."""

    _extracted = {}

    def __init__(self, path, instance_name="instance", logging_on=False):
        self.path = path
        self.md = fmpy.read_model_description(path)
        if path not in Slave._extracted:
            Slave._extracted[path] = fmpy.extract(path)
        self.unzip = Slave._extracted[path]
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.n = sum(1 for name in self.vars if name.startswith("tau["))
        self.messages = []
        self.initialized = False
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzip,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self._callbacks = self._make_callbacks()
        self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)

    _next_env = 1

    def _make_callbacks(self):
        env = Slave._next_env
        Slave._next_env += 1
        _ROUTES[env] = self.messages
        cb = fmi2CallbackFunctions()
        cb.logger = _DISPATCH
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        cb.componentEnvironment = env
        if addLoggerProxy is not None:
            addLoggerProxy(byref(cb))  # s_logger = _DISPATCH (the same for every Slave)
        return cb

    # ----- names ---------------------------------------------------------------------------------
    def vr(self, name):
        """Value reference of the variable `name` (KeyError naming it when the FMU has none)."""
        try:
            return self.vars[name].valueReference
        except KeyError:
            raise KeyError(f"{self.path} has no variable {name!r}") from None

    def vrs(self, prefix, count=None):
        """Value references of `prefix[1]`..`prefix[count]` (count: the joints by default)."""
        return [self.vr(f"{prefix}[{i}]") for i in range(1, (count or self.n) + 1)]

    def has(self, name):
        return name in self.vars

    def enum_value(self, name, item):
        """The integer of Enumeration item `item` of variable `name`."""
        v = self.vars[name]
        for it in v.declaredType.items:
            if it.name == item:
                return int(it.value)
        raise KeyError(f"{name}: no item {item!r} in {[it.name for it in v.declaredType.items]}")

    def enum_items(self, name):
        return [it.name for it in self.vars[name].declaredType.items]

    # ----- values --------------------------------------------------------------------------------
    def set(self, name, value):
        """Sets one variable by name according to its type."""
        v = self.vars[name]
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type == "Enumeration":
            value = self.enum_value(name, value) if isinstance(value, str) else int(value)
            self.fmu.setInteger([v.valueReference], [value])
        elif v.type == "Integer":
            self.fmu.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(value)])
        else:
            self.fmu.setString([v.valueReference], [str(value).encode()])

    def get(self, name):
        v = self.vars[name]
        if v.type == "Real":
            return self.fmu.getReal([v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            return self.fmu.getInteger([v.valueReference])[0]
        if v.type == "Boolean":
            return bool(self.fmu.getBoolean([v.valueReference])[0])
        return self.fmu.getString([v.valueReference])[0]

    def init(self, params=None, start_time=0.0, stop_time=None):
        """setupExperiment, the parameters (name → value), then initialization mode in and out."""
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        for name, value in (params or {}).items():
            self.set(name, value)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.initialized = True

    def reset(self):
        self.fmu.reset()
        self.initialized = False

    def free(self):
        """fmi2Terminate (only where FMI 2.0 allows it: after initialization; a refusal is ignored, e.g.
        after an error) and fmi2FreeInstance."""
        if self.initialized:
            try:
                self.fmu.terminate()
            except Exception:
                pass
        self.fmu.freeInstance()

    @classmethod
    def cleanup(cls):
        for d in cls._extracted.values():
            shutil.rmtree(d, ignore_errors=True)
        cls._extracted.clear()


atexit.register(Slave.cleanup)  # the extracted FMUs (temporary directories) go when the process ends
