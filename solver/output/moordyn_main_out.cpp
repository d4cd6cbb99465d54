#include "solver/output/fixed_width.hpp"
#include "solver/output/output_files.hpp"
#include "solver/output/text_sink.hpp"

namespace vivfarm::output {
namespace {

class MainOutFile final : public OutputFile {
 public:
  MainOutFile(TextSink sink, std::vector<MainChannel> channels)
      : sink_(std::move(sink)), channels_(std::move(channels)) {
    row_.clear();
    append_right(row_, "Time", kTimeWidth);
    for (const auto& c : channels_) append_right(row_, c.name, kValueWidth);
    row_ += '\n';
    append_right(row_, "(s)", kTimeWidth);
    for (const auto& c : channels_) append_right(row_, c.unit, kValueWidth);
    row_ += '\n';
    sink_.append(row_);
  }

  void write(double t, const physics::System& sys, const physics::StateVec& x,
             const metrics::RunMetrics&) override {
    row_.clear();
    append_time(row_, t);
    for (const auto& c : channels_) append_value(row_, c.read(t, sys, x));
    row_ += '\n';
    sink_.append(row_);
  }

  Status close() override { return sink_.close(); }

 private:
  TextSink sink_;
  std::vector<MainChannel> channels_;
  std::string row_;
};

}  // namespace

Expected<std::unique_ptr<OutputFile>> open_main_out(const std::filesystem::path& path,
                                                    std::vector<MainChannel> channels) {
  auto sink = TextSink::open(path);
  if (!sink) return sink.error();
  return std::unique_ptr<OutputFile>(std::make_unique<MainOutFile>(std::move(*sink), std::move(channels)));
}

}  // namespace vivfarm::output
