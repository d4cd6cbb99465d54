#include "solver/run/ic_file.hpp"

#include <Eigen/Geometry>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace vivfarm::run {
namespace {

using model::Vec3;

// One instance of the file: a rows x cols block, row major.
struct Block {
  std::uint64_t rows = 0, cols = 0;
  std::vector<double> v;
  double at(std::uint64_t r, std::uint64_t c) const { return v[static_cast<size_t>(r * cols + c)]; }
  std::string shape() const { return std::to_string(rows) + " x " + std::to_string(cols); }
};

std::uint64_t little_endian_word(const unsigned char* p) {
  std::uint64_t w = 0;
  for (int k = 7; k >= 0; --k) w = (w << 8) | p[k];
  return w;
}

constexpr std::size_t kHeaderBytes = 7 + 2 + 8;  // "MoorDyn", version, word count

// The instances of a MoorDyn state file's bytes.
Expected<std::vector<Block>> read_blocks(const std::vector<unsigned char>& b, const std::string& where) {
  if (b.size() < kHeaderBytes || std::memcmp(b.data(), "MoorDyn", 7) != 0)
    return Error{where + ": not a MoorDyn state file (it does not start with 'MoorDyn')"};
  const int major = b[7], minor = b[8];
  if (major < 2 || (major == 2 && minor < 4))
    return Error{where + ": written by MoorDyn " + std::to_string(major) + "." + std::to_string(minor) +
                 "; files of MoorDyn 2.4 and later are read"};
  const std::uint64_t n = little_endian_word(b.data() + 9);
  const std::uint64_t data = b.size() - kHeaderBytes;
  if (data % 8 != 0 || n != data / 8)
    return Error{where + ": declares " + std::to_string(n) + " words of data but holds " +
                 std::to_string(data) + " bytes"};
  std::size_t at = kHeaderBytes;
  const auto next = [&]() {
    const std::uint64_t w = little_endian_word(b.data() + at);
    at += 8;
    return w;
  };
  const auto words_left = [&]() -> std::uint64_t { return (b.size() - at) / 8; };
  if (words_left() < 1) return Error{where + ": holds no instance count"};
  const std::uint64_t count = next();
  std::vector<Block> blocks;
  for (std::uint64_t k = 0; k < count; ++k) {
    if (words_left() < 2) return Error{where + ": ends inside instance " + std::to_string(k + 1)};
    Block blk;
    blk.rows = next();
    blk.cols = next();
    if (blk.cols != 0 && blk.rows > words_left() / blk.cols)
      return Error{where + ": instance " + std::to_string(k + 1) + " (" + blk.shape() +
                   ") is longer than the file"};
    blk.v.reserve(static_cast<size_t>(blk.rows * blk.cols));
    for (std::uint64_t j = 0; j < blk.rows * blk.cols; ++j) blk.v.push_back(std::bit_cast<double>(next()));
    blocks.push_back(std::move(blk));
  }
  if (words_left() != 0)
    return Error{where + ": " + std::to_string(words_left()) + " words after its " + std::to_string(count) +
                 " instances"};
  return blocks;
}

}  // namespace

Status load_ic_file(const std::filesystem::path& path, const deck::Deck& deck, const model::Model& m,
                    physics::StateVec& x) {
  const std::string where = "fileIC " + path.string();
  std::ifstream f(path, std::ios::binary);
  if (!f) return Error{where + ": cannot be read"};
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)),
                                         std::istreambuf_iterator<char>());
  auto read = read_blocks(bytes, where);
  if (!read) return read.error();
  const std::vector<Block>& blocks = *read;
  const size_t expected = deck.bodies.size() + deck.rods.size() + deck.points.size() + deck.lines.size();
  if (blocks.size() != expected || m.rods.size() != deck.rods.size() ||
      m.points.size() != deck.points.size() || m.lines.size() != deck.lines.size())
    return Error{where + ": holds " + std::to_string(blocks.size()) + " objects, the deck " +
                 std::to_string(expected) + " (" + std::to_string(deck.bodies.size()) + " bodies, " +
                 std::to_string(deck.rods.size()) + " rods, " + std::to_string(deck.points.size()) +
                 " points, " + std::to_string(deck.lines.size()) + " lines)"};
  const auto wrong_shape = [&](const std::string& object, const Block& blk, const std::string& wanted) {
    return Error{where + ": " + object + " is " + blk.shape() + " in the file, " + wanted + " in the deck"};
  };
  size_t k = 0;
  for (const auto& body : deck.bodies) {
    if (blocks[k].rows != 1 || blocks[k].cols != 13)
      return wrong_shape("body " + std::to_string(body.id), blocks[k], "1 x 13");
    ++k;
  }
  const int nv = m.n_pos;
  for (const auto& rod : m.rods) {
    const Block& blk = blocks[k++];
    if (blk.rows != 1 || blk.cols != 13)
      return wrong_shape("rod " + std::to_string(rod.deck_id), blk, "1 x 13");
    if (rod.state_offset < 0) continue;
    // End A and the rotation of the deck axis q0 into the centre and axis of the state.
    const Vec3 a(blk.at(0, 0), blk.at(0, 1), blk.at(0, 2));
    const Eigen::Quaterniond q(blk.at(0, 6), blk.at(0, 3), blk.at(0, 4), blk.at(0, 5));  // w, x, y, z
    const Vec3 e = q.normalized() * Vec3((rod.r_b0 - rod.r_a0).normalized());
    const Vec3 v_a(blk.at(0, 7), blk.at(0, 8), blk.at(0, 9)), w(blk.at(0, 10), blk.at(0, 11), blk.at(0, 12));
    x.segment<3>(rod.state_offset) = a + 0.5 * rod.length * e;
    x.segment<3>(rod.state_offset + 3) = e;
    x.segment<3>(nv + rod.state_offset) = v_a + w.cross(0.5 * rod.length * e);
    x.segment<3>(nv + rod.state_offset + 3) = w;
  }
  for (const auto& p : m.points) {
    const Block& blk = blocks[k++];
    if (blk.rows != 1 || blk.cols != 6)
      return wrong_shape("point " + std::to_string(p.deck_id), blk, "1 x 6");
    if (p.state_offset < 0) continue;
    for (std::uint64_t c = 0; c < 3; ++c) {
      x[p.state_offset + static_cast<int>(c)] = blk.at(0, c);
      x[nv + p.state_offset + static_cast<int>(c)] = blk.at(0, c + 3);
    }
  }
  for (const auto& line : m.lines) {
    const Block& blk = blocks[k++];
    const auto rows = static_cast<std::uint64_t>(line.n_segs - 1);
    const std::uint64_t cols = line.viv ? 7 : 6;
    if (blk.rows != rows || blk.cols != cols)
      return wrong_shape("line " + std::to_string(line.deck_id), blk,
                         std::to_string(rows) + " x " + std::to_string(cols));
    for (std::uint64_t i = 0; i < rows; ++i) {
      const int o = line.state_offset + 3 * static_cast<int>(i);
      for (std::uint64_t c = 0; c < 3; ++c) {
        x[o + static_cast<int>(c)] = blk.at(i, c);
        x[nv + o + static_cast<int>(c)] = blk.at(i, c + 3);
      }
      if (line.viv) x[2 * nv + line.phase_offset + static_cast<int>(i)] = blk.at(i, 6);
    }
  }
  if (!x.allFinite()) return Error{where + ": holds values that are not finite numbers"};
  return ok_status();
}

}  // namespace vivfarm::run
