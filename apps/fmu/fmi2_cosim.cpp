// The FMU's shared library (binaries/linux64/gearsim.so): the FMI 2.0 co-simulation functions
// over one gearilc::FmuModel per instance. Every function catches what the model throws and
// reports it through the importer's logger: a bad parameter or config (with its key path), a
// communication step off the sampling grid, a solver failure with its time and state.

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "fmi2Functions.h"
#include "gearilc/config/error.hpp"
#include "gearilc/integrate/integrator.hpp"
#include "gearilc/io/fmu_archive.hpp"
#include "gearilc/io/fmu_model.hpp"

namespace {

// the co-simulation states of FMI 2.0 (section 4.2.4), as bits so a function names the ones
// it may be called in
enum State : unsigned {
  kInstantiated = 1u << 0,
  kInitialisation = 1u << 1,
  kStepping = 1u << 2,  // stepComplete
  kTerminated = 1u << 3,
  kError = 1u << 4,
};
constexpr unsigned kAny = kInstantiated | kInitialisation | kStepping | kTerminated | kError;

struct Instance {
  std::string name;
  fmi2CallbackFunctions callbacks{};
  bool logging = false;
  std::unique_ptr<gearilc::FmuModel> model;
  State state = kInstantiated;
  double stop_time_s = 0.0;
};

// the importer's logger; '#' escaped as FMI 2.0 asks (section 2.1.5); never throws
void Log(const fmi2CallbackFunctions* cb, const char* name, fmi2Status status, const std::string& message) noexcept {
  if (!cb || !cb->logger) return;
  try {
    std::string m;
    for (char c : message) m += c == '#' ? std::string("##") : std::string(1, c);
    cb->logger(cb->componentEnvironment, name, status, status == fmi2OK ? "logAll" : "logStatusError", "%s", m.c_str());
  } catch (...) {
    cb->logger(cb->componentEnvironment, name, status, "logStatusError", "%s", "(a message that could not be formed)");
  }
}

const char* StateName(State s) {
  switch (s) {
    case kInstantiated: return "instantiated";
    case kInitialisation: return "initialization mode";
    case kStepping: return "step complete";
    case kTerminated: return "terminated";
    case kError: return "error";
  }
  return "?";
}

Instance* Of(fmi2Component c) { return static_cast<Instance*>(c); }

// run body in the states allowed; an exception becomes fmi2Error with the reason logged (a
// solver failure puts the instance in error)
template <class F>
fmi2Status Guard(fmi2Component c, const char* what, unsigned allowed, F&& body) noexcept {
  Instance* in = Of(c);
  if (!in) return fmi2Error;
  if (!(in->state & allowed)) {
    Log(&in->callbacks, in->name.c_str(), fmi2Error,
        std::string(what) + " is not allowed in the state " + StateName(in->state) +
            (in->state == kError ? " (reset or free the instance)" : ""));
    return fmi2Error;
  }
  try {
    return body(*in);
  } catch (const gearilc::SolverFailure& e) {
    in->state = kError;
    Log(&in->callbacks, in->name.c_str(), fmi2Error, std::string(what) + ": solver failure: " + e.what());
  } catch (const std::exception& e) {
    Log(&in->callbacks, in->name.c_str(), fmi2Error, std::string(what) + ": " + e.what());
  } catch (...) {
    Log(&in->callbacks, in->name.c_str(), fmi2Error, std::string(what) + ": an unknown error");
  }
  return fmi2Error;
}

// the states a value may be read or set in: reads from initialisation on (also after an
// error, for diagnosis), sets before terminating
constexpr unsigned kGetStates = kInitialisation | kStepping | kTerminated | kError;
constexpr unsigned kSetStates = kInstantiated | kInitialisation | kStepping;

// a file: URI's path ("file:///a/b%20c", "file:/a/b")
std::string UriPath(const std::string& uri) {
  std::string p = uri;
  if (p.rfind("file://", 0) == 0) p = p.substr(7);
  else if (p.rfind("file:", 0) == 0) p = p.substr(5);
  if (p.rfind("localhost/", 0) == 0) p = p.substr(9);
  std::string out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] == '%' && i + 2 < p.size()) {
      out += static_cast<char>(std::stoi(p.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += p[i];
    }
  }
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

fmi2Status Refuse(Instance& in, const std::string& message) {
  Log(&in.callbacks, in.name.c_str(), fmi2Error, message);
  return fmi2Error;
}

template <class T>
fmi2Status GetValues(fmi2Component c, const fmi2ValueReference vr[], size_t n, T value[], gearilc::FmuType type,
                     const char* what) {
  return Guard(c, what, kGetStates, [&](Instance& in) {
    if (n > 0 && (!vr || !value)) return Refuse(in, std::string(what) + ": a null array");
    const auto& vars = in.model->variables();
    for (size_t i = 0; i < n; ++i) {
      if (vr[i] >= vars.size() || vars[vr[i]].type != type)
        return Refuse(in, std::string(what) + ": value reference " + std::to_string(vr[i]) + " is not a variable of this type");
      value[i] = static_cast<T>(in.model->Get(vr[i]));
    }
    return fmi2OK;
  });
}

template <class T>
fmi2Status SetValues(fmi2Component c, const fmi2ValueReference vr[], size_t n, const T value[], gearilc::FmuType type,
                     const char* what) {
  return Guard(c, what, kSetStates, [&](Instance& in) {
    if (n > 0 && (!vr || !value)) return Refuse(in, std::string(what) + ": a null array");
    const auto& vars = in.model->variables();
    for (size_t i = 0; i < n; ++i) {
      if (vr[i] >= vars.size() || vars[vr[i]].type != type)
        return Refuse(in, std::string(what) + ": value reference " + std::to_string(vr[i]) + " is not a variable of this type");
      if (vars[vr[i]].causality == gearilc::FmuCausality::kParameter && in.state == kStepping)
        return Refuse(in, std::string(what) + ": " + vars[vr[i]].name + " is a fixed parameter: set it before "
                                                                          "initialisation ends");
      in.model->Set(vr[i], static_cast<double>(value[i]));
    }
    return fmi2OK;
  });
}

fmi2Status Unsupported(fmi2Component c, const char* what) noexcept {
  Instance* in = Of(c);
  if (in) {
    try {
      Log(&in->callbacks, in->name.c_str(), fmi2Error, std::string(what) + " is not supported by this FMU");
    } catch (...) {
    }
  }
  return fmi2Error;
}

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean /*visible*/, fmi2Boolean loggingOn) {
  const char* name = instanceName ? instanceName : "gearsim";
  if (fmuType != fmi2CoSimulation) {
    Log(functions, name, fmi2Error, "this FMU is for co-simulation only (model exchange would hand event location to "
                                    "the importer's integrator)");
    return nullptr;
  }
  try {
    if (!fmuResourceLocation) throw std::runtime_error("no resource location given");
    const std::string config = UriPath(fmuResourceLocation) + "/config.yaml";
    std::ifstream f(config, std::ios::binary);
    if (!f) throw std::runtime_error(config + ": cannot read the FMU's config");
    std::ostringstream text;
    text << f.rdbuf();
    auto in = std::make_unique<Instance>();
    in->name = name;
    if (functions) in->callbacks = *functions;
    in->logging = loggingOn != fmi2False;
    in->model = std::make_unique<gearilc::FmuModel>(text.str(), config);
    const std::string guid = gearilc::io::FmuGuid(in->model->config());
    if (!fmuGUID || guid != fmuGUID)
      throw std::runtime_error(std::string("the GUID ") + (fmuGUID ? fmuGUID : "(none)") + " is not this FMU's (" + guid +
                               "): modelDescription.xml and resources/config.yaml disagree");
    return in.release();
  } catch (const std::exception& e) {
    Log(functions, name, fmi2Error, std::string("fmi2Instantiate: ") + e.what());
  } catch (...) {
    Log(functions, name, fmi2Error, "fmi2Instantiate: an unknown error");
  }
  return nullptr;
}

void fmi2FreeInstance(fmi2Component c) { delete Of(c); }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[]) {
  if (!Of(c)) return fmi2Error;  // (any state)
  Of(c)->logging = loggingOn != fmi2False;
  return fmi2OK;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean /*toleranceDefined*/, fmi2Real /*tolerance*/,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  return Guard(c, "fmi2SetupExperiment", kInstantiated, [&](Instance& in) {
    // the integrator's tolerances are the config's numerics (parameters), not the master's
    if (startTime != 0.0)
      return Refuse(in, "fmi2SetupExperiment: the task starts at t = 0, the start time " + std::to_string(startTime) +
                            " s is not supported");
    in.stop_time_s = stopTimeDefined ? stopTime : 0.0;
    return fmi2OK;
  });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  return Guard(c, "fmi2EnterInitializationMode", kInstantiated, [&](Instance& in) {
    in.state = kInitialisation;
    return fmi2OK;
  });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return Guard(c, "fmi2ExitInitializationMode", kInitialisation, [&](Instance& in) {
    in.model->Initialize(in.stop_time_s);
    in.state = kStepping;
    return fmi2OK;
  });
}

fmi2Status fmi2Terminate(fmi2Component c) {
  return Guard(c, "fmi2Terminate", kStepping | kError, [&](Instance& in) {
    in.state = kTerminated;
    return fmi2OK;
  });
}

fmi2Status fmi2Reset(fmi2Component c) {
  return Guard(c, "fmi2Reset", kAny, [&](Instance& in) {
    in.model->Reset();
    in.stop_time_s = 0.0;
    in.state = kInstantiated;
    return fmi2OK;
  });
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return GetValues(c, vr, nvr, value, gearilc::FmuType::kReal, "fmi2GetReal");
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
  return GetValues(c, vr, nvr, value, gearilc::FmuType::kInteger, "fmi2GetInteger");
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2Boolean[]) {
  return nvr == 0 ? fmi2OK : Unsupported(c, "fmi2GetBoolean (the FMU has no Boolean variables)");
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2String[]) {
  return nvr == 0 ? fmi2OK : Unsupported(c, "fmi2GetString (the FMU has no String variables)");
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return SetValues(c, vr, nvr, value, gearilc::FmuType::kReal, "fmi2SetReal");
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
  return SetValues(c, vr, nvr, value, gearilc::FmuType::kInteger, "fmi2SetInteger");
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Boolean[]) {
  return nvr == 0 ? fmi2OK : Unsupported(c, "fmi2SetBoolean (the FMU has no Boolean variables)");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2String[]) {
  return nvr == 0 ? fmi2OK : Unsupported(c, "fmi2SetString (the FMU has no String variables)");
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate*) { return Unsupported(c, "fmi2GetFMUstate"); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate) { return Unsupported(c, "fmi2SetFMUstate"); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate*) { return Unsupported(c, "fmi2FreeFMUstate"); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate, size_t*) {
  return Unsupported(c, "fmi2SerializedFMUstateSize");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate, fmi2Byte[], size_t) {
  return Unsupported(c, "fmi2SerializeFMUstate");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte[], size_t, fmi2FMUstate*) {
  return Unsupported(c, "fmi2DeSerializeFMUstate");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2ValueReference[],
                                        size_t, const fmi2Real[], fmi2Real[]) {
  return Unsupported(c, "fmi2GetDirectionalDerivative");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                       const fmi2Real[]) {
  return Unsupported(c, "fmi2SetRealInputDerivatives (inputs are held on the sampling grid)");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[]) {
  return Unsupported(c, "fmi2GetRealOutputDerivatives");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean /*noSetFMUStatePriorToCurrentPoint*/) {
  return Guard(c, "fmi2DoStep", kStepping, [&](Instance& in) {
    in.model->DoStep(currentCommunicationPoint, communicationStepSize);
    return fmi2OK;
  });
}
fmi2Status fmi2CancelStep(fmi2Component c) { return Unsupported(c, "fmi2CancelStep (doStep is synchronous)"); }

// the status of an asynchronous step: doStep is synchronous, so the kinds that ask about a
// pending step are fmi2Discard (as the Reference FMUs answer)
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) { return Of(c) ? fmi2Discard : fmi2Error; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  if (!Of(c) || !value) return fmi2Error;
  if (s != fmi2LastSuccessfulTime) return fmi2Discard;
  *value = Of(c)->model->time_s();
  return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return Of(c) ? fmi2Discard : fmi2Error;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  if (!Of(c) || !value) return fmi2Error;
  if (s != fmi2Terminated) return fmi2Discard;
  *value = fmi2False;  // the FMU never ends a simulation on its own
  return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return Of(c) ? fmi2Discard : fmi2Error;
}

}  // extern "C"
