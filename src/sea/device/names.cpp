// The words of the device core's enums: one base::EnumTable per enum, read by its to_string (declared beside
// each enum: messages.hpp, chirp.hpp, reference.hpp, controller_params.hpp). The host prints them (a NACK's
// reason and detail, a fault, a state); the device itself never does. The texts are part of the tools'
// messages: change them with the tests that quote them.
#include "sea/base/enum_table.hpp"
#include "sea/device/chirp.hpp"
#include "sea/device/controller_params.hpp"
#include "sea/device/messages.hpp"
#include "sea/device/reference.hpp"

namespace sea::device {
namespace {

constexpr base::EnumTable<Nack, 10> kNackNames{{{Nack::kOk, "ok"},
                                                {Nack::kBadFrame, "bad frame"},
                                                {Nack::kUnknownMsg, "unknown message"},
                                                {Nack::kBadLength, "bad length"},
                                                {Nack::kInvalidParam, "invalid parameter"},
                                                {Nack::kWrongState, "wrong state"},
                                                {Nack::kNoVerifiedParams, "no verified parameters"},
                                                {Nack::kHashMismatch, "hash mismatch"},
                                                {Nack::kFaultLatched, "fault latched"},
                                                {Nack::kBusy, "busy"}}};

constexpr base::EnumTable<Fault, 6> kFaultNames{{{Fault::kNone, "none"},
                                                 {Fault::kWatchdog, "watchdog"},
                                                 {Fault::kYLimit, "y limit"},
                                                 {Fault::kInvalidParams, "invalid parameters"},
                                                 {Fault::kSensor, "sensor"},
                                                 {Fault::kInternal, "internal"}}};

constexpr base::EnumTable<State, 4> kStateNames{
    {{State::kIdle, "idle"}, {State::kExciting, "exciting"}, {State::kRunning, "running"}, {State::kFault, "fault"}}};

constexpr base::EnumTable<LimitsError, 5> kLimitsErrorNames{
    {{LimitsError::kOk, "ok"},
     {LimitsError::kNonFinite, "a limit is not a finite number"},
     {LimitsError::kUMax, "u_max out of range"},
     {LimitsError::kYMax, "y_max out of range"},
     {LimitsError::kWatchdog, "watchdog_ms out of range"}}};

constexpr base::EnumTable<ChirpError, 11> kChirpErrorNames{
    {{ChirpError::kOk, "ok"},
     {ChirpError::kNonFinite, "a parameter is not a finite number"},
     {ChirpError::kBadSampleRate, "sample rate is zero or above the device's maximum"},
     {ChirpError::kBadFrequency, "frequencies must be >= 0 and below Nyquist (sample rate / 2)"},
     {ChirpError::kBadDuration, "duration must be positive and at least two samples"},
     {ChirpError::kBadAmplitude, "amplitude must be >= 0"},
     {ChirpError::kBadFade, "fade must be >= 0 and at most half the duration"},
     {ChirpError::kBadSettle, "settle time must be >= 0"},
     {ChirpError::kBadDecimate, "decimate must be >= 1"},
     {ChirpError::kBadRepeat, "repeat must be >= 1"},
     {ChirpError::kTooLong, "the excitation exceeds 2^31 samples"}}};

constexpr base::EnumTable<ReferenceError, 10> kReferenceErrorNames{
    {{ReferenceError::kOk, "ok"},
     {ReferenceError::kBadKind, "unknown reference kind"},
     {ReferenceError::kNonFinite, "a reference parameter is not a finite number"},
     {ReferenceError::kBadFrequency, "frequency must be > 0 and below Nyquist"},
     {ReferenceError::kBadStart, "start time must be >= 0"},
     {ReferenceError::kBadDuration, "duration must be >= 0 and below 2^31 samples"},
     {ReferenceError::kBadTable, "reference table incomplete or times not increasing"},
     {ReferenceError::kBadSampleRate, "sample rate is zero"},
     {ReferenceError::kBadDecimate, "decimate must be >= 1"},
     {ReferenceError::kBadSweep, "chirp sweep must last at least two samples and below 2^31 samples"}}};

constexpr base::EnumTable<ParamError, 16> kParamErrorNames{
    {{ParamError::kOk, "ok"},
     {ParamError::kBadLength, "bad length"},
     {ParamError::kBadMagic, "not a controller parameter blob"},
     {ParamError::kBadVersion, "unsupported parameter schema version"},
     {ParamError::kBadEnum, "enum or flag out of range"},
     {ParamError::kNonFinite, "non-finite value"},
     {ParamError::kBadOrder, "plant order out of range"},
     {ParamError::kUnsupportedRate, "unsupported sample rate"},
     {ParamError::kUnstableLoop, "discrete nominal loop not stable"},
     {ParamError::kUnstableObserver, "observer not stable"},
     {ParamError::kBadFilter, "bad DOB filter"},
     {ParamError::kBadGain, "bad gain"},
     {ParamError::kBadLimits, "bad limits"},
     {ParamError::kNotMeasurable, "state estimate not realizable from y"},
     {ParamError::kEstimatorConflict, "DOB and ESO together, or the jump detector without the ESO"},
     {ParamError::kBadDetector, "bad jump detector (window, threshold or variance)"}}};

}  // namespace

const char* to_string(Nack n) { return base::name_or(kNackNames, n, "unknown reason"); }
const char* to_string(Fault f) { return base::name_or(kFaultNames, f, "unknown fault"); }
const char* to_string(State s) { return base::name_or(kStateNames, s, "unknown state"); }
const char* to_string(LimitsError e) { return base::name_or(kLimitsErrorNames, e, "unknown detail"); }
const char* to_string(ChirpError e) { return base::name_or(kChirpErrorNames, e, "unknown chirp error"); }
const char* to_string(ReferenceError e) { return base::name_or(kReferenceErrorNames, e, "unknown reference error"); }
const char* to_string(ParamError e) { return base::name_or(kParamErrorNames, e, "unknown"); }

}  // namespace sea::device
