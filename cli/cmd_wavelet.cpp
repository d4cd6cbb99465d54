// `vivfarm wavelet FILE.csv --column NAME[,NAME...] -o OUT.csv`: the Morlet wavelet power
// spectrum of columns of a time series (a run's metric series, or any CSV with a time
// column), as one tidy CSV with the cone of influence marked. docs/wavelets.md.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/frequency_grid.hpp"
#include "analysis/morlet.hpp"
#include "analysis/morlet_cwt.hpp"
#include "analysis/sampled_signal.hpp"
#include "analysis/series_csv.hpp"
#include "base/text.hpp"
#include "cli/command_registry.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_guard.hpp"

namespace vivfarm::cli {
namespace {

// Without --fmax: 25 Hz, above the example cables' VIV and the harmonics the BNES scatter
// it to, or half the Nyquist frequency when that is lower (the wavelet's band is whole).
constexpr double kDefaultFmax = 25.0;  // Hz

struct WaveletArgs {
  std::string input;
  std::vector<std::string> columns;
  std::string time_column = "t";
  std::optional<double> fmin;  // Hz; default: the middle half of the record outside the cone
  std::optional<double> fmax;  // Hz; default: min(kDefaultFmax, Nyquist / 2)
  int voices = 16;
  double bandwidth = 1.5;
  double centre = 1.0;
  std::string window_text;  // "A,B", s
  std::optional<int> stride;
  bool keep_mean = false;
  std::string output;
};

// Derived numbers in messages: four significant digits.
std::string brief(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

// The metric series ends with a row at t-end that need not fall on its step
// (docs/outputs.md, "When rows are written"): a last interval shorter than the one before
// is dropped, said on stderr, rather than refusing the whole series as uneven.
void drop_short_last_row(analysis::SeriesColumns& s) {
  const std::size_t n = s.time.size();
  if (n < 3) return;
  const double last = s.time[n - 1] - s.time[n - 2];
  const double step = s.time[n - 2] - s.time[n - 3];
  if (!(step > 0) || !(last < step * (1.0 - analysis::kUniformTolerance)) || !(last > 0)) return;
  spdlog::warn(
      "dropped the last row (line {}, t = {} s): it comes {} s after the one before, not the series' "
      "step {} s (the closing row at t-end of a metric series)",
      s.lines[n - 1], text::format_real(s.time[n - 1]), brief(last), brief(step));
  s.time.pop_back();
  for (auto& column : s.values) column.pop_back();
  s.lines.pop_back();
}

void append_number(std::string& out, double v, int precision, std::chars_format format) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, format, precision);
  out.append(buf, res.ptr);
}

// One column's rows of the tidy table, by time then frequency: column, t, frequency, power,
// in_cone. Written in blocks of about 1 MiB.
bool write_tidy(std::ostream& out, const std::string& column, const analysis::WaveletPower& map) {
  std::string block;
  for (std::size_t j = 0; j < map.n_times; ++j) {
    const double t = map.t0 + map.dt * static_cast<double>(j);
    for (std::size_t k = 0; k < map.frequencies.size(); ++k) {
      block += column;
      block += ',';
      append_number(block, t, 10, std::chars_format::general);
      block += ',';
      append_number(block, map.frequencies[k], 10, std::chars_format::general);
      block += ',';
      append_number(block, map.at(k, j), 9, std::chars_format::scientific);
      block += map.in_cone(k, j) ? ",1\n" : ",0\n";
    }
    if (block.size() > (1u << 20)) {
      out.write(block.data(), static_cast<std::streamsize>(block.size()));
      block.clear();
    }
  }
  out.write(block.data(), static_cast<std::streamsize>(block.size()));
  return static_cast<bool>(out);
}

int run_wavelet(const WaveletArgs& a) {
  auto fail = [](const std::string& message, int code) {
    std::cerr << "vivfarm wavelet: " << message << "\n";
    return code;
  };
  if (a.output != "-")
    if (const std::string why = overwrites_input("-o", a.output, {{a.input, "the input CSV"}}); !why.empty())
      return fail(why, kExitBadInput);
  auto wavelet = analysis::make_morlet(a.bandwidth, a.centre);
  if (!wavelet) return fail(wavelet.error().message, kExitBadInput);

  auto series = analysis::read_series_csv(a.input, a.time_column, a.columns);
  if (!series) return fail(series.error().message, kExitBadInput);
  if (!a.window_text.empty()) {
    std::vector<double> window;
    if (const std::string bad = split_numbers(a.window_text, window); !bad.empty())
      return fail("--window: " + bad, kExitBadInput);
    if (window.size() != 2)
      return fail(
          "--window: expected two times A,B in s, got " + std::to_string(window.size()) + " number(s)",
          kExitBadInput);
    auto inside = analysis::window_of(*series, window[0], window[1], analysis::kMinSamples);
    if (!inside) return fail("--window " + inside.error().message, kExitBadInput);
    series = std::move(inside);
  }
  drop_short_last_row(*series);
  std::vector<analysis::SampledSignal> signals;
  for (std::size_t c = 0; c < series->names.size(); ++c) {
    auto signal = analysis::make_sampled_signal(series->time, series->values[c],
                                                a.input + " column " + series->names[c]);
    if (!signal) return fail(signal.error().message, kExitBadInput);
    signals.push_back(std::move(*signal));
  }
  const analysis::SampledSignal& first = signals.front();
  const double record = first.t_end() - first.t0;
  const double nyquist = 0.5 / first.dt;
  const double fmin = a.fmin ? *a.fmin : 4.0 * std::sqrt(wavelet->bandwidth) * wavelet->centre / record;
  const double fmax = a.fmax ? *a.fmax : std::min(kDefaultFmax, 0.5 * nyquist);
  auto frequencies = analysis::log_frequency_grid(fmin, fmax, a.voices);
  if (!frequencies) {
    std::string how = frequencies.error().message;
    if (!a.fmin)
      how += " (fmin " + brief(fmin) + " Hz is the default for a record of " + brief(record) + " s)";
    if (!a.fmax) how += " (fmax " + brief(fmax) + " Hz is the default; give --fmax)";
    return fail(how, kExitBadInput);
  }
  const auto stride = static_cast<std::size_t>(
      a.stride ? *a.stride : std::max(1, static_cast<int>(std::floor(1.0 / (4.0 * fmax * first.dt)))));

  analysis::CwtOptions options;
  options.subtract_mean = !a.keep_mean;
  std::vector<analysis::WaveletPower> maps;
  for (std::size_t c = 0; c < signals.size(); ++c) {
    auto map = analysis::wavelet_power(signals[c], *frequencies, *wavelet, options, stride);
    if (!map) return fail(series->names[c] + ": " + map.error().message, kExitBadInput);
    maps.push_back(std::move(*map));
  }

  std::ofstream file;
  if (a.output != "-") {
    file.open(a.output, std::ios::binary | std::ios::trunc);
    if (!file) return fail("cannot create " + a.output + ": " + std::strerror(errno), kExitFailure);
  }
  std::ostream& out = a.output == "-" ? std::cout : file;
  out << "column,t,frequency,power,in_cone\n";
  for (std::size_t c = 0; c < maps.size(); ++c)
    if (!write_tidy(out, series->names[c], maps[c]))
      return fail(a.output == "-" ? "cannot write to standard output" : "writing " + a.output + " failed",
                  kExitFailure);
  out.flush();
  if (!out)
    return fail(a.output == "-" ? "cannot write to standard output" : "writing " + a.output + " failed",
                kExitFailure);

  const analysis::WaveletPower& m = maps.front();
  std::string names;
  for (const auto& n : series->names) names += (names.empty() ? "" : ", ") + n;
  char summary[512];
  std::snprintf(
      summary, sizeof summary,
      "wrote %zu rows to %s: %s; cmor%s-%s at %zu frequencies from %s to %s Hz, %zu times from %s to %s s "
      "every %s s\n",
      maps.size() * m.n_times * m.frequencies.size(), a.output == "-" ? "stdout" : a.output.c_str(),
      names.c_str(), text::format_real(wavelet->bandwidth).c_str(),
      text::format_real(wavelet->centre).c_str(), m.frequencies.size(), brief(m.frequencies.front()).c_str(),
      brief(m.frequencies.back()).c_str(), m.n_times, text::format_real(m.t0).c_str(),
      text::format_real(m.t0 + m.dt * double(m.n_times - 1)).c_str(), brief(m.dt).c_str());
  // With the table on stdout, the summary goes to stderr.
  std::fputs(summary, a.output == "-" ? stderr : stdout);
  return kExitOk;
}

const RegisterCommand reg(80, "wavelet", [](CLI::App& app, int& exit_code) {
  auto args = std::make_shared<WaveletArgs>();
  auto* cmd = app.add_subcommand(
      "wavelet", "Morlet wavelet power spectra of columns of a time-series CSV, with the cone of influence");
  cmd->add_option("file", args->input,
                  "CSV with a header row and one row per sample (the <deck>_metrics.csv of `vivfarm simulate "
                  "--out`, or any such table with a time column)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--column", args->columns,
                  "the column(s) to analyse, comma-separated or repeated (y_z-5, s_rel_1, P_VIV, ...)")
      ->required()
      ->delimiter(',')
      ->check(non_empty("a column name"));
  cmd->add_option("--time-column", args->time_column, "the time column, s; evenly spaced")
      ->default_val("t")
      ->check(non_empty("a column name"));
  cmd->add_option("--fmin", args->fmin,
                  "lowest frequency, Hz [default: 4 sqrt(B) C / T for a record of T s, where the cone of "
                  "influence leaves the middle half of the record]")
      ->check(positive_number("Hz"));
  cmd->add_option("--fmax", args->fmax,
                  "highest frequency, Hz, at most Nyquist 1/(2 dt) [default: 25, or Nyquist/2 if lower]")
      ->check(positive_number("Hz"));
  cmd->add_option("--voices", args->voices,
                  "frequencies per octave, log-spaced (at least; fmin and fmax are both on the grid)")
      ->default_val(16)
      ->transform(whole_number(1, analysis::kMaxVoices, "a whole number from 1 to 1024"));
  cmd->add_option("--bandwidth", args->bandwidth,
                  "the wavelet's B in PyWavelets' cmorB-C: larger is finer in frequency, coarser in time")
      ->default_val(1.5)
      ->check(positive_number(""));
  cmd->add_option("--centre", args->centre, "the wavelet's C in cmorB-C: frequency = C / scale")
      ->default_val(1.0)
      ->check(positive_number(""));
  cmd->add_option("--window", args->window_text,
                  "analyse only the rows with A <= t <= B, s (a negative A: --window=-1,5)")
      ->type_name("A,B");
  cmd->add_option("--stride", args->stride,
                  "write every K-th sample's power (the transform uses every sample) [default: the most that "
                  "keeps rows at most 1/(4 fmax) apart]")
      ->transform(whole_number(1, 1000000000, "a whole number >= 1"));
  cmd->add_flag("--keep-mean", args->keep_mean,
                "transform each column as it is; by default its mean is taken out first, so that the zeros "
                "beyond the record make no step at its ends");
  cmd->add_option("-o,--output", args->output, "CSV to write (replaced whole), or - for stdout")
      ->required()
      ->check(file_name("a CSV file name or -"));
  cmd->footer(
      "Output: a tidy CSV, one row per (column, time, frequency), by column, then time, then\n"
      "frequency: column (the name), t (s), frequency (Hz), power (the column's unit squared:\n"
      "|W|^2 with W = (1/a) integral x(t) conj(psi((t-b)/a)) dt, a = C/f, so a tone\n"
      "A cos(2 pi f t) has power A^2/4 at its frequency), in_cone (1 where the record's ends\n"
      "reach the coefficient: within sqrt(B) C/f of either end). The default cmor1.5-1.0\n"
      "resolves two equal tones whose frequencies differ by a ratio above 1.326. A metric\n"
      "series' last row, at t-end and off its step, is dropped with a warning. A summary line\n"
      "goes to stdout (to stderr with -o -). See docs/wavelets.md.\n"
      "Exit codes: 0 ok, 1 the output cannot be written, 2 bad input (file, column, times,\n"
      "frequencies, wavelet).");
  cmd->callback([args, &exit_code] { exit_code = run_wavelet(*args); });
});

}  // namespace
}  // namespace vivfarm::cli
