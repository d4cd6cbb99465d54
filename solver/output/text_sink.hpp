// An output file written in large blocks: rows are appended to a memory
// buffer and reach the disk when the buffer passes its threshold and at
// close(). Opening fails as a value naming the path; a later write failure
// is remembered (ok() turns false) and returned by close().
#pragma once

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace vivfarm::output {

class TextSink {
 public:
  static Expected<TextSink> open(const std::filesystem::path& path);

  TextSink(TextSink&&) noexcept = default;
  TextSink& operator=(TextSink&&) noexcept = default;
  ~TextSink();

  void append(std::string_view text);
  // Writes what is buffered and closes the file; later appends are dropped.
  // An error naming the path if any write since opening failed (disk full).
  Status close();
  bool ok() const { return ok_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const;
  };
  TextSink(std::filesystem::path path, std::FILE* file);
  void drain();
  void fail();

  std::filesystem::path path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::string buffer_;
  bool ok_ = true;
  int write_errno_ = 0;  // errno of the first failed write
};

}  // namespace vivfarm::output
