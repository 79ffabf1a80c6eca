// Deploying a controller parameter set to a device and starting a run with it, verified end to end.
//
//   auto set = upload_controller(session, params);   // write, commit, read back, compare
//   if (!set) ...                                     // refused: nothing may run
//   upload_reference_table(session, table);          // only for a table reference
//   start_run(session, *set, {.reference = ref, .decimate = 1});
//
// The sequence (wire spec: src/sea/device/README.md): the blob from device::encode() goes out in
// PARAM_WRITE chunks of up to device::kMaxParamChunk bytes; PARAM_COMMIT carries the host's CRC-32/IEEE of
// the blob, the device decodes and validates the staged bytes and ACKs with its own CRC-32, which must equal
// the host's; then every byte is read back with PARAM_READ and compared with what was sent. Only then does
// the caller get a VerifiedSet, and start_run() takes nothing else, so a run with an unverified set cannot
// be written. After a readback mismatch the device's set is retired (a PARAM_COMMIT of length 0, which the
// device refuses but which clears its committed set), so no other host can run it by accident either.
//
// Errors (link::Error; the message is one line naming the step and the numbers):
//   kFault     the device refused the set's content ("invalid parameters: ..." with the ParamError) or the
//              read-back differs ("readback mismatch: ..."): the names sea-run reports, exit 5;
//   kProtocol  the staged blob's hash differed from the host's (bytes corrupted on the way) on every
//              attempt, or the device ACKed another hash than the host computed;
//   the errors of Session::command() (kTimeout, kNack, kIo, kDisconnected) otherwise.
// It does not decide what to run (the app) or watch the run (Session::poll()).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sea/device/controller.hpp"
#include "sea/device/reference.hpp"
#include "sea/link/error.hpp"
#include "sea/link/session.hpp"

namespace sea::link {

struct UploadOptions {
  // Whole uploads tried when the device reports that the staged bytes do not hash to the host's CRC (a
  // corrupted chunk): a second attempt rides out a burst of line noise; a link that always corrupts fails.
  int attempts = 2;
  std::size_t chunk_bytes = device::kMaxParamChunk;  // 1..kMaxParamChunk
};

// A parameter set the device accepted, hashed as the host did and read back byte for byte.
class VerifiedSet {
 public:
  uint32_t hash() const { return hash_; }
  const std::vector<uint8_t>& blob() const { return blob_; }
  int attempts() const { return attempts_; }      // uploads it took
  std::size_t chunks() const { return chunks_; }  // PARAM_WRITE frames of the successful upload

 private:
  friend Result<VerifiedSet> upload_blob(Session&, std::span<const uint8_t>, const UploadOptions&);
  VerifiedSet() = default;
  uint32_t hash_ = 0;
  std::vector<uint8_t> blob_;
  int attempts_ = 0;
  std::size_t chunks_ = 0;
};

// The blob device::encode() makes of p (kParamBytes long).
std::vector<uint8_t> encode_params(const device::ControllerParams& p);

// CRC-32/IEEE of a blob: the hash the device acknowledges and stamps on every telemetry frame.
uint32_t blob_hash(std::span<const uint8_t> blob);

Result<VerifiedSet> upload_controller(Session& session, const device::ControllerParams& params,
                                      const UploadOptions& options = {});
// The same for a blob already encoded (tests send damaged ones).
Result<VerifiedSet> upload_blob(Session& session, std::span<const uint8_t> blob, const UploadOptions& options = {});

// REF_POINT for every point of the table (1..kMaxReferencePoints points). Errors: those of command().
Result<void> upload_reference_table(Session& session, const device::ReferenceTable& table);

struct RunRequest {
  device::ReferenceParams reference{};  // kind, amplitude, frequency, start, offset, duration (0 = until STOP)
  uint16_t decimate = 1;
};

// Turns the session's activity on (heartbeat, gap counting from seq 0) and sends RUN_START with the set's
// hash. Errors: those of command() (kNack with the reason, e.g. the reference refused); the activity is
// turned off again on failure.
Result<void> start_run(Session& session, const VerifiedSet& set, const RunRequest& request);

}  // namespace sea::link
