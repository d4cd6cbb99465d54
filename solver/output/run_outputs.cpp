#include "solver/output/run_outputs.hpp"

#include <system_error>

#include "solver/output/output_files.hpp"

namespace vivfarm::run {

Expected<std::vector<std::unique_ptr<run::StepObserver>>> make_run_outputs(
    const deck::Deck& deck, const model::Model& model, const RunSettings& settings,
    const std::vector<run::SensorInfo>& sensors) {
  std::vector<std::unique_ptr<run::StepObserver>> out;
  const std::filesystem::path& dir = settings.out_dir;
  if (dir.empty()) return out;
  // Everything that can be refused is checked before any file is made.
  auto channels = output::resolve_main_channels(deck, model);
  if (!channels) return channels.error();
  std::vector<std::string> line_flags;
  for (const auto& line : model.lines) {
    auto flags = output::line_out_flags(line);
    if (!flags)
      return Error{(deck.path.empty() ? std::string("deck") : deck.path.string()) + ": " +
                   flags.error().message};
    line_flags.push_back(std::move(*flags));
  }

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{"cannot create output folder " + dir.string() + ": " + ec.message()};
  // A deck made in code has no file name; its outputs are named "deck".
  const std::string stem = deck.path.empty() ? std::string("deck") : deck.path.stem().string();

  auto main = output::open_main_out(dir / (stem + ".out"), std::move(*channels));
  if (!main) return main.error();
  out.push_back(std::move(*main));
  for (std::size_t k = 0; k < model.lines.size(); ++k) {
    if (line_flags[k].empty()) continue;
    const auto path = dir / (stem + "_Line" + std::to_string(model.lines[k].deck_id) + ".out");
    auto file = output::open_line_out(path, model, static_cast<int>(k), line_flags[k]);
    if (!file) return file.error();
    out.push_back(std::move(*file));
  }
  if (settings.write_metric_series) {
    auto csv = output::open_metric_series(dir / (stem + "_metrics.csv"), model, sensors);
    if (!csv) return csv.error();
    out.push_back(std::move(*csv));
  }
  return out;
}

}  // namespace vivfarm::run
