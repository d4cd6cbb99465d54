#include "solver/output/text_sink.hpp"

#include <cerrno>
#include <cstring>

namespace vivfarm::output {
namespace {

// Large enough that a line file of a 40-segment cable (about 10 kB a row)
// reaches the disk every hundred rows, small enough to stay out of the way.
constexpr std::size_t kDrainBytes = std::size_t{1} << 20;

}  // namespace

void TextSink::FileCloser::operator()(std::FILE* f) const {
  if (f != nullptr) std::fclose(f);
}

TextSink::TextSink(std::filesystem::path path, std::FILE* file) : path_(std::move(path)), file_(file) {
  buffer_.reserve(kDrainBytes + 4096);
}

TextSink::~TextSink() { (void)close(); }

Expected<TextSink> TextSink::open(const std::filesystem::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr)
    return Error{"cannot open output file " + path.string() + " for writing: " + std::strerror(errno)};
  return TextSink(path, f);
}

void TextSink::append(std::string_view text) {
  if (!file_) return;
  buffer_.append(text);
  if (buffer_.size() >= kDrainBytes) drain();
}

void TextSink::drain() {
  if (!file_ || buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_.get()) != buffer_.size()) fail();
  buffer_.clear();
}

void TextSink::fail() {
  if (ok_) write_errno_ = errno;
  ok_ = false;
}

Status TextSink::close() {
  if (file_) {
    drain();
    if (std::fflush(file_.get()) != 0) fail();
    if (std::fclose(file_.release()) != 0) fail();
  }
  if (ok_) return ok_status();
  return Error{"cannot write output file " + path_.string() + ": " +
               (write_errno_ != 0 ? std::strerror(write_errno_) : "write failed")};
}

}  // namespace vivfarm::output
