// Asking a running coordinator for its live view (`vivfarm status --connect`,
// and the progress of `vivfarm run`): one StatusRequest over a short-lived
// DEALER, answered with a StatusReply or not at all within the timeout.
#pragma once

#include <chrono>
#include <string>

#include "base/expected.hpp"
#include "proto/curve_keys.hpp"
#include "proto/vivfarm.pb.h"

namespace vivfarm::coordinator {

// With `keys` enabled, over CURVE: the coordinator must list keys.own's public key.
Expected<wire::StatusReply> request_live_status(const std::string& endpoint,
                                                std::chrono::milliseconds timeout,
                                                const proto::CurveClientKeys& keys = {});

}  // namespace vivfarm::coordinator
