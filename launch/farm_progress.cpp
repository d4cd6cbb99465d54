#include "launch/farm_progress.hpp"

#include <exception>

#include "coordinator/status_client.hpp"

namespace vivfarm::launch {

Expected<FarmProgress> ask_progress(const std::string& endpoint, std::chrono::milliseconds timeout,
                                    const proto::CurveClientKeys* keys) {
  try {
    const auto reply = coordinator::request_live_status(endpoint, timeout,
                                                        keys != nullptr ? *keys : proto::CurveClientKeys{});
    if (!reply) return reply.error();
    FarmProgress p;
    p.cases_total = reply->cases_total();
    p.done = reply->done();
    p.failed = reply->failed();
    p.running = reply->running();
    p.workers_alive = reply->workers_alive();
    p.results_per_s = reply->results_per_s();
    p.eta_s = reply->eta_s();
    return p;
  } catch (const std::exception& e) {
    return Error{"status request to " + endpoint + ": " + e.what()};
  }
}

}  // namespace vivfarm::launch
