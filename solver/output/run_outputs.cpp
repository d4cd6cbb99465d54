#include "solver/output/run_outputs.hpp"

#include <system_error>
#include <utility>
#include <vector>

#include "solver/output/output_files.hpp"

namespace vivfarm::output {
namespace {

class RunOutputs final : public run::StepObserver {
 public:
  RunOutputs(std::filesystem::path dir, bool metric_series)
      : dir_(std::move(dir)), metric_series_(metric_series) {}

  Status on_start(const run::RunStart& start, std::vector<std::string>& notes) override {
    const deck::Deck& deck = start.deck;
    const model::Model& model = start.model;
    // Everything that can be refused is checked before any file is made.
    auto channels = resolve_main_channels(deck, model);
    if (!channels) return channels.error();
    std::vector<std::string> line_flags;
    for (const auto& line : model.lines) {
      auto flags = line_out_flags(line);
      if (!flags)
        return Error{(deck.path.empty() ? std::string("deck") : deck.path.string()) + ": " +
                     flags.error().message};
      line_flags.push_back(std::move(*flags));
    }

    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) return Error{"cannot create output folder " + dir_.string() + ": " + ec.message()};
    // A deck made in code has no file name; its outputs are named "deck".
    const std::string stem = deck.path.empty() ? std::string("deck") : deck.path.stem().string();

    auto main = open_main_out(dir_ / (stem + ".out"), std::move(*channels));
    if (!main) return main.error();
    files_.push_back(std::move(*main));
    for (std::size_t k = 0; k < model.lines.size(); ++k) {
      if (line_flags[k].empty()) continue;
      const auto path = dir_ / (stem + "_Line" + std::to_string(model.lines[k].deck_id) + ".out");
      auto file = open_line_out(path, model, static_cast<int>(k), line_flags[k]);
      if (!file) return file.error();
      files_.push_back(std::move(*file));
    }
    if (metric_series_) {
      auto csv = open_metric_series(dir_ / (stem + "_metrics.csv"), model, start.sensors);
      if (!csv) return csv.error();
      files_.push_back(std::move(*csv));
    }
    // MoorDyn writes <deck>_Rod<n>.out for a rod's RodOutputs flags; here a rod is read through
    // the main file's ROD<n> channels only. Said, not silently dropped.
    for (const auto& rod : deck.rods)
      if (!rod.outputs.empty() && rod.outputs != "-")
        notes.push_back("rod " + std::to_string(rod.id) + "'s RodOutputs '" + rod.outputs +
                        "' make no file here (no <deck>_Rod<n>.out); its ROD" + std::to_string(rod.id) +
                        "PX..VZ channels in OUTPUTS give the rod's motion");
    return ok_status();
  }

  void on_sample(double t, const physics::System& sys, const physics::StateVec& x,
                 const metrics::RunMetrics& metrics) override {
    for (auto& f : files_) f->write(t, sys, x, metrics);
  }

  std::vector<std::string> finish() override {
    std::vector<std::string> errors;
    for (auto& f : files_)
      if (Status closed = f->close(); !closed) errors.push_back(closed.error().message);
    return errors;
  }

 private:
  std::filesystem::path dir_;
  bool metric_series_;
  std::vector<std::unique_ptr<OutputFile>> files_;
};

}  // namespace

std::unique_ptr<run::StepObserver> open_run_outputs(std::filesystem::path dir, bool metric_series) {
  return std::make_unique<RunOutputs>(std::move(dir), metric_series);
}

}  // namespace vivfarm::output
