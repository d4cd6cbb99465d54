#include <array>

#include "solver/output/fixed_width.hpp"
#include "solver/output/output_files.hpp"
#include "solver/output/segment_forces.hpp"
#include "solver/output/text_sink.hpp"

namespace vivfarm::output {
namespace {

// MoorDyn's order of the line-file blocks, less K (curvature) and b (seabed).
constexpr std::string_view kWrittenFlags = "pvUDVtcsd";
// Letters that make MoorDyn open a line file.
constexpr std::string_view kFileFlags = "pvUDVKctsd";

constexpr std::array<char, 3> kAxes{'x', 'y', 'z'};

struct Block {
  char flag;
  bool per_node;      // nodes 0..N, else segments 1..N
  bool vector;        // three columns (x, y, z), else one
  const char* label;  // MoorDyn's column suffix after Node<i> / Seg<j>
  const char* unit;
};

Block block_of(char flag) {
  switch (flag) {
    case 'p':
      return {flag, true, true, "p", "(m)"};
    case 'v':
      return {flag, true, true, "v", "(m/s)"};
    case 'U':
      return {flag, true, true, "U", "(m/s)"};
    case 'D':
      return {flag, true, true, "D", "(N)"};
    case 'V':
      return {flag, true, true, "V", "(N)"};
    case 't':
      return {flag, false, false, "Te", "(N)"};
    case 'c':
      return {flag, false, true, "c", "(N)"};
    case 's':
      return {flag, false, false, "St", "(-)"};
    default:
      return {flag, false, false, "dSt", "(-/s)"};
  }
}

class LineOutFile final : public OutputFile {
 public:
  LineOutFile(TextSink sink, int line, int n_segs, std::string flags)
      : sink_(std::move(sink)), line_(static_cast<std::size_t>(line)), flags_(std::move(flags)) {
    std::string names, units;
    append_right(names, "Time", kTimeWidth);
    append_right(units, "(s)", kTimeWidth);
    for (char f : flags_) {
      const Block b = block_of(f);
      const int first = b.per_node ? 0 : 1;
      for (int i = first; i <= n_segs; ++i) {
        const std::string stem = (b.per_node ? "Node" : "Seg") + std::to_string(i) + b.label;
        if (b.vector) {
          for (char a : kAxes) {
            append_right(names, stem + a, kValueWidth);
            append_right(units, b.unit, kValueWidth);
          }
        } else {
          append_right(names, stem, kValueWidth);
          append_right(units, b.unit, kValueWidth);
        }
      }
    }
    sink_.append(names + '\n' + units + '\n');
  }

  void write(double t, const physics::System& sys, const physics::StateVec&,
             const metrics::RunMetrics&) override {
    const auto& line = sys.model().lines[line_];
    const auto& w = sys.lines()[line_];
    const int N = line.n_segs;
    const auto nodes = static_cast<std::size_t>(N) + 1;
    row_.clear();
    append_time(row_, t);
    const auto vec = [&](const model::Vec3& v) {
      for (int a = 0; a < 3; ++a) append_value(row_, v[a]);
    };
    for (char f : flags_) {
      switch (f) {
        case 'p':
          for (std::size_t i = 0; i < nodes; ++i) vec(w.r[i]);
          break;
        case 'v':
          for (std::size_t i = 0; i < nodes; ++i) vec(w.rd[i]);
          break;
        case 'U':
          for (std::size_t i = 0; i < nodes; ++i) {
            const auto u = sys.model().current.velocity(w.r[i].z(), t);
            vec(model::Vec3(u[0], u[1], u[2]));
          }
          break;
        case 'D':
          for (std::size_t i = 0; i < nodes; ++i) vec(w.drag[i]);
          break;
        case 'V':
          for (std::size_t i = 0; i < nodes; ++i) vec(w.lift[i]);
          break;
        case 't':
          for (int j = 0; j < N; ++j) append_value(row_, segment_spring_force(line, w, j).norm());
          break;
        case 'c':
          for (int j = 0; j < N; ++j) vec(segment_damping_force(line, w, j));
          break;
        case 's':
          for (int j = 0; j < N; ++j) append_value(row_, segment_strain(line, w, j));
          break;
        default:
          for (int j = 0; j < N; ++j) append_value(row_, segment_strain_rate(line, w, j));
          break;
      }
    }
    row_ += '\n';
    sink_.append(row_);
  }

  Status close() override { return sink_.close(); }

 private:
  TextSink sink_;
  std::size_t line_;
  std::string flags_;
  std::string row_;
};

}  // namespace

Expected<std::string> line_out_flags(const model::LineModel& line) {
  const std::string& given = line.outputs;
  if (given.find_first_of(kFileFlags) == std::string::npos) return std::string{};
  for (char f : {'K', 'b'}) {
    if (given.find(f) != std::string::npos)
      return Error{"line " + std::to_string(line.deck_id) + ": output flag '" + std::string(1, f) + "' (" +
                   (f == 'K' ? "node curvature" : "seabed contact force") + ") in LineOutputs '" + given +
                   "' is not written (flags written: p v U D V t c s d)"};
  }
  std::string out;
  for (char f : kWrittenFlags)
    if (given.find(f) != std::string::npos) out += f;
  return out;
}

Expected<std::unique_ptr<OutputFile>> open_line_out(const std::filesystem::path& path,
                                                    const model::Model& model, int line,
                                                    const std::string& flags) {
  auto sink = TextSink::open(path);
  if (!sink) return sink.error();
  const int n_segs = model.lines[static_cast<std::size_t>(line)].n_segs;
  return std::unique_ptr<OutputFile>(std::make_unique<LineOutFile>(std::move(*sink), line, n_segs, flags));
}

}  // namespace vivfarm::output
