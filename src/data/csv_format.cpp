#include "legtune/data/csv_format.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/resample.hpp"
#include "legtune/data/sign_check.hpp"
#include "loader_common.hpp"

namespace legtune::data {
namespace {

// Column positions in kCsvColumns; the channels follow in Channel order from kFirstChannelColumn.
enum Column : std::size_t {
  kSubjectCol,
  kMassCol,
  kActivityCol,
  kSpeedCol,
  kInclineCol,
  kStrideCol,
  kDurationCol,
  kPhaseCol,
  kFirstChannelColumn,
};
constexpr std::size_t kColumnCount = kCsvColumns.size();
static_assert(kColumnCount == kFirstChannelColumn + kChannelCount);

std::size_t column_of(Channel c) {
  return kFirstChannelColumn + index_of(c);
}

/// Converts a channel value between the file's unit and the library's.
double from_file_unit(Channel c, double v) {
  return is_angle(c) ? deg_to_rad(v) : v;
}
double to_file_unit(Channel c, double v) {
  return is_angle(c) ? rad_to_deg(v) : v;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

/// The most bytes of a file's text quoted in a message.
constexpr std::size_t kMaxQuotedBytes = 80;

/// A position in the file, for messages: "data.csv:12".
struct Where {
  std::string_view file;
  std::size_t line;
  std::string str() const { return std::string(file) + ":" + std::to_string(line); }
};

[[noreturn]] void fail(const Where& w, std::size_t col, std::string_view expected,
                       std::string_view got) {
  // Quoted with escapes and cut: a field may hold terminal escapes or megabytes.
  throw_unexpected(w.str(), kCsvColumns[col], expected, quoted_text(got, kMaxQuotedBytes));
}

double parse_number(std::string_view text, const Where& w, std::size_t col) {
  std::string_view digits = text;
  if (digits.starts_with('+')) digits.remove_prefix(1);  // from_chars does not take a '+'
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || ec != std::errc{} || end != digits.data() + digits.size()) {
    fail(w, col, "a number", text);
  }
  if (!std::isfinite(value)) fail(w, col, "a finite number (no NaN or Inf)", text);
  return value;
}

double parse_bounded(std::string_view text, const Where& w, std::size_t col, double lo, double hi,
                     bool lo_open, bool hi_open) {
  const double v = parse_number(text, w, col);
  const bool below = lo_open ? !(v > lo) : !(v >= lo);
  const bool above = hi_open ? !(v < hi) : !(v <= hi);
  if (below || above) {
    const std::string range = std::string(lo_open ? "(" : "[") + format_number(lo) + ", " +
                              format_number(hi) + (hi_open ? ")" : "]");
    fail(w, col, "a value in " + range, text);
  }
  return v;
}

long long parse_stride_id(std::string_view text, const Where& w) {
  long long id = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || id < 0) {
    fail(w, kStrideCol, "a non-negative integer stride id", text);
  }
  return id;
}

using Fields = std::array<std::string_view, kColumnCount>;

Fields split_row(std::string_view line, const Where& w) {
  Fields f{};
  std::size_t count = 0, start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      if (count < kColumnCount) f[count] = trim(line.substr(start, i - start));
      ++count;
      start = i + 1;
    }
  }
  if (count != kColumnCount) {
    throw Error(w.str() + ": row: expected " + std::to_string(kColumnCount) +
                " comma-separated fields (the header's columns), got " + std::to_string(count));
  }
  return f;
}

void check_header(std::string_view line, std::string_view file) {
  const Where w{file, 1};
  if (trim(line) == csv_header()) return;
  std::size_t col = 0, start = 0;
  for (std::size_t i = 0; i <= line.size() && col < kColumnCount; ++i) {
    if (i == line.size() || line[i] == ',') {
      const auto got = trim(line.substr(start, i - start));
      if (got != kCsvColumns[col]) {
        throw Error(w.str() + ": header: column " + std::to_string(col + 1) + ": expected '" +
                    std::string(kCsvColumns[col]) + "', got " + quoted_text(got, kMaxQuotedBytes) +
                    " (the header must be exactly: " + csv_header() + ")");
      }
      ++col;
      start = i + 1;
    }
  }
  throw Error(w.str() + ": header: expected exactly '" + csv_header() + "', got " +
              quoted_text(trim(line), kMaxQuotedBytes));
}

/// One row's identity: which stride of which subject at which task.
struct StrideKey {
  std::string subject;
  Task task;
  long long stride = 0;
  auto operator<=>(const StrideKey&) const = default;
};

std::string describe(const StrideKey& k) {
  return "stride " + std::to_string(k.stride) + " of " + k.subject + " " +
         legtune::describe(k.task);
}

/// The rows of one stride as read, before resampling.
struct StrideRows {
  StrideKey key;
  std::size_t first_line = 0, last_line = 0;
  std::array<bool, kChannelCount> present{};
  std::optional<double> duration_s;
  std::vector<double> phase;
  std::vector<std::array<double, kChannelCount>> values;  ///< SI
};

/// A trial under construction: strides already resampled to the grid.
struct TrialRows {
  std::size_t subject = 0;
  Task task;
  std::array<bool, kChannelCount> present{};
  std::size_t first_line = 0;
  std::vector<Eigen::MatrixXd> strides;  ///< 150 × channels present
  std::vector<std::optional<double>> durations_s;
};

class CsvReader {
 public:
  CsvReader(std::string_view file, const LoadSettings& settings)
      : file_(file), settings_(settings) {}

  void row(std::string_view line, std::size_t number) {
    const Where w{file_, number};
    const Fields f = split_row(line, w);
    StrideKey key = parse_key(f, w);
    check_mass(key.subject, f[kMassCol], w);
    if (!current_ || current_->key != key) {
      finish_stride();
      start_stride(std::move(key), f, w);
    }
    add_sample(f, w);
  }

  Dataset finish() {
    finish_stride();
    if (trials_.empty()) throw Error(std::string(file_) + ": no data rows after the header");
    return build();
  }

 private:
  StrideKey parse_key(const Fields& f, const Where& w) const {
    StrideKey key;
    if (f[kSubjectCol].empty()) fail(w, kSubjectCol, "a subject id", f[kSubjectCol]);
    key.subject = std::string(f[kSubjectCol]);
    const auto activity = parse_activity(f[kActivityCol]);
    if (!activity) fail(w, kActivityCol, "walk, sit_to_stand or stand_to_sit", f[kActivityCol]);
    if (*activity == Activity::kWalk) {
      key.task = walking_task(parse_bounded(f[kSpeedCol], w, kSpeedCol, 0.0, 10.0, true, false),
                              parse_bounded(f[kInclineCol], w, kInclineCol, -90, 90, false, false));
    } else {
      for (std::size_t col : {kSpeedCol, kInclineCol}) {
        if (!f[col].empty())
          fail(w, col, "an empty field for " + std::string(to_string(*activity)), f[col]);
      }
      key.task = sit_stand_task(*activity);
    }
    key.stride = parse_stride_id(f[kStrideCol], w);
    return key;
  }

  void check_mass(const std::string& subject, std::string_view text, const Where& w) {
    // The one mass range is the plausibility setting's, checked here for the line number.
    const PlausibilityLimits& p = settings_.plausibility;
    const double mass = parse_number(text, w, kMassCol);
    if (!(mass >= p.mass_min_kg && mass <= p.mass_max_kg)) {
      fail(w, kMassCol,
           "a body mass in [" + format_number(p.mass_min_kg) + ", " + format_number(p.mass_max_kg) +
               "] kg (plausibility.mass_min_kg, plausibility.mass_max_kg)",
           text);
    }
    const auto [it, inserted] = masses_.try_emplace(subject, mass, w.line);
    if (!inserted && it->second.first != mass) {
      fail(w, kMassCol,
           format_number(it->second.first) + " kg as on line " + std::to_string(it->second.second) +
               " for subject " + subject + " (one mass per subject)",
           text);
    }
  }

  void start_stride(StrideKey key, const Fields& f, const Where& w) {
    if (const auto it = seen_.find(key); it != seen_.end()) {
      throw Error(w.str() + ": stride: duplicate stride: " + describe(key) +
                  " already appeared on lines " + std::to_string(it->second) +
                  "ff.; expected each stride's rows once, together");
    }
    seen_.emplace(key, w.line);
    current_.emplace();
    current_->key = std::move(key);
    current_->first_line = w.line;
    for (Channel c : kAllChannels) current_->present[index_of(c)] = !f[column_of(c)].empty();
    if (!f[kDurationCol].empty()) {
      current_->duration_s =
          parse_bounded(f[kDurationCol], w, kDurationCol, 0.0, 60.0, true, false);
    }
  }

  void add_sample(const Fields& f, const Where& w) {
    StrideRows& s = *current_;
    s.last_line = w.line;
    const double phase = parse_bounded(f[kPhaseCol], w, kPhaseCol, 0.0, 1.0, false, true);
    if (!s.phase.empty() && !(phase > s.phase.back())) {
      fail(w, kPhaseCol,
           "a phase above the previous row's " + format_number(s.phase.back()) +
               " (strictly increasing within " + describe(s.key) + ")",
           f[kPhaseCol]);
    }
    const std::string_view duration = f[kDurationCol];
    if (s.duration_s ? duration.empty() || parse_number(duration, w, kDurationCol) != *s.duration_s
                     : !duration.empty()) {
      fail(w, kDurationCol,
           "the same value as the stride's first row (line " + std::to_string(s.first_line) + ")",
           duration);
    }
    std::array<double, kChannelCount> v{};
    for (Channel c : kAllChannels) {
      const std::size_t col = column_of(c);
      const bool present = s.present[index_of(c)];
      if (present != !f[col].empty()) {
        fail(w, col,
             std::string(present ? "a number" : "an empty field") +
                 " like the stride's first row (line " + std::to_string(s.first_line) +
                 "; a column is empty for a whole stride or not at all)",
             f[col]);
      }
      v[index_of(c)] = present ? from_file_unit(c, parse_number(f[col], w, col)) : 0.0;
    }
    s.phase.push_back(phase);
    s.values.push_back(v);
  }

  void finish_stride() {
    if (!current_) return;
    StrideRows s = std::move(*current_);
    current_.reset();
    const std::string where =
        std::string(file_) + ":" + std::to_string(s.first_line) + "-" + std::to_string(s.last_line);
    if (s.phase.size() < kMinCsvSamplesPerStride) {
      throw_unexpected(
          where, "phase",
          "at least " + std::to_string(kMinCsvSamplesPerStride) + " samples in " + describe(s.key),
          std::to_string(s.phase.size()));
    }
    TrialRows& trial = trial_for(s);
    trial.strides.push_back(resample(s, where));
    trial.durations_s.push_back(s.duration_s);
  }

  TrialRows& trial_for(const StrideRows& s) {
    const auto subject = subject_index(s.key.subject);
    const auto key = std::make_pair(subject, s.key.task);
    auto it = trial_index_.find(key);
    if (it == trial_index_.end()) {
      it = trial_index_.emplace(key, trials_.size()).first;
      trials_.push_back(TrialRows{subject, s.key.task, s.present, s.first_line, {}, {}});
    }
    TrialRows& t = trials_[it->second];
    for (Channel c : kAllChannels) {
      if (t.present[index_of(c)] != s.present[index_of(c)]) {
        const Where w{file_, s.first_line};
        const bool want = t.present[index_of(c)];
        throw_unexpected(w.str(), kCsvColumns[column_of(c)],
                         std::string(want ? "numbers" : "an empty column") +
                             " as in the trial's first stride (line " +
                             std::to_string(t.first_line) +
                             "; a channel is present in every stride of a trial or in none)",
                         want ? "an empty column" : "numbers");
      }
    }
    return t;
  }

  Eigen::MatrixXd resample(const StrideRows& s, const std::string& where) {
    std::vector<Channel> present;
    for (Channel c : kAllChannels) {
      if (s.present[index_of(c)]) present.push_back(c);
    }
    Eigen::MatrixXd values(static_cast<Eigen::Index>(s.phase.size()),
                           static_cast<Eigen::Index>(present.size()));
    for (std::size_t i = 0; i < s.phase.size(); ++i) {
      for (std::size_t p = 0; p < present.size(); ++p) {
        values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(p)) =
            s.values[i][index_of(present[p])];
      }
    }
    if (!is_phase_grid(s.phase)) ++resampled_;
    try {
      return resample_to_phase_grid(s.phase, values, resample_scheme_for(s.key.task.activity));
    } catch (const Error& e) {
      throw Error(where + ": phase: " + describe(s.key) + ": " + e.what());
    }
  }

  std::size_t subject_index(const std::string& id) {
    for (std::size_t i = 0; i < subjects_.size(); ++i) {
      if (subjects_[i].id == id) return i;
    }
    subjects_.push_back({id, masses_.at(id).first});
    return subjects_.size() - 1;
  }

  Dataset build() {
    std::vector<Trial> trials;
    std::size_t estimated_durations = 0;
    detail::ToeOffTally toe_off;
    for (TrialRows& rows : trials_) {
      Trial t;
      t.subject = rows.subject;
      t.task = rows.task;
      const auto n = static_cast<Eigen::Index>(rows.strides.size());
      Eigen::Index p = 0;
      for (Channel c : kAllChannels) {
        if (!rows.present[index_of(c)]) continue;
        StrideBlock& block = t.channels[index_of(c)];
        block.resize(static_cast<Eigen::Index>(kPhasePoints), n);
        for (Eigen::Index j = 0; j < n; ++j)
          block.col(j) = rows.strides[static_cast<std::size_t>(j)].col(p);
        ++p;
      }
      t.stride_duration_s.resize(n);
      for (Eigen::Index j = 0; j < n; ++j) {
        const auto& d = rows.durations_s[static_cast<std::size_t>(j)];
        estimated_durations += d ? 0 : 1;
        t.stride_duration_s[j] = d ? *d : detail::estimated_duration_s(t.task, settings_);
      }
      detail::fill_toe_off(t, toe_off);
      trials.push_back(std::move(t));
    }
    Dataset data(std::move(subjects_), std::move(trials), std::string(file_), false);
    detail::check_plausible(data, settings_);
    if (resampled_ > 0) {
      data.add_note(std::to_string(resampled_) +
                    " strides resampled to the 150-point phase grid (periodic cubic spline for "
                    "walking, not-a-knot cubic spline for sit-stand)");
    }
    if (auto note = detail::duration_note(estimated_durations, "were empty in the file", settings_);
        !note.empty()) {
      data.add_note(std::move(note));
    }
    for (auto& note : detail::toe_off_notes(toe_off)) data.add_note(std::move(note));
    for (auto& note : sign_check_notes(check_signs(data))) data.add_note(std::move(note));
    return data;
  }

  std::string_view file_;
  const LoadSettings& settings_;
  std::map<std::string, std::pair<double, std::size_t>> masses_;  ///< mass, first line
  std::map<StrideKey, std::size_t> seen_;                         ///< stride → first line
  std::optional<StrideRows> current_;
  std::vector<Subject> subjects_;
  std::vector<TrialRows> trials_;
  std::map<std::pair<std::size_t, Task>, std::size_t> trial_index_;
  std::size_t resampled_ = 0;
};

void append_number(std::string& out, double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, end);
}

}  // namespace

std::string csv_header() {
  std::string h;
  for (std::string_view c : kCsvColumns) {
    if (!h.empty()) h += ',';
    h += c;
  }
  return h;
}

std::string_view csv_column(Channel channel) {
  return kCsvColumns[column_of(channel)];
}

Dataset parse_csv(std::string_view text, std::string_view name, const LoadSettings& settings) {
  validate(settings);
  std::size_t pos = 0, line_number = 0;
  const auto next_line = [&]() -> std::optional<std::string_view> {
    if (pos >= text.size()) return std::nullopt;
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    return line;
  };
  const auto header = next_line();
  if (!header) {
    throw Error(std::string(name) + ":1: header: expected '" + csv_header() +
                "', got an empty file");
  }
  check_header(*header, name);
  CsvReader reader(name, settings);
  while (const auto line = next_line()) {
    if (trim(*line).empty()) {
      // Blank lines are tolerated only at the end of the file.
      if (text.find_first_not_of(" \t\r\n", pos) == std::string_view::npos) break;
      throw Error(std::string(name) + ":" + std::to_string(line_number) +
                  ": row: expected a data row, got an empty line");
    }
    reader.row(*line, line_number);
  }
  return reader.finish();
}

/// The header is checked before the file is read whole: a file that is not this format (a
/// gigabyte of NUL bytes, another CSV) is refused after reading at most its first line.
void check_header_first(const std::filesystem::path& path) {
  constexpr std::size_t kMaxHeaderBytes = 4096;  // the header is about 330 bytes
  require_regular_file(path, kCsvFileKind);
  std::ifstream in(path, std::ios::binary);
  std::string start(kMaxHeaderBytes, '\0');
  in.read(start.data(), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(in.gcount()));
  const std::size_t end = start.find('\n');
  if (end == std::string::npos && start.size() == kMaxHeaderBytes) {
    throw Error(path.string() + ":1: header: expected '" + csv_header() + "', got a first line " +
                "longer than " + std::to_string(kMaxHeaderBytes) + " bytes, starting " +
                quoted_text(start, kMaxQuotedBytes));
  }
  if (!start.empty()) check_header(std::string_view(start).substr(0, end), path.string());
}

Dataset read_csv(const std::filesystem::path& path, const LoadSettings& settings) {
  check_header_first(path);
  const std::string text = read_file(path, kCsvFileKind);
  return parse_csv(text, path.string(), settings);
}

std::string to_csv(const Dataset& data) {
  std::string out = csv_header() + "\n";
  for (const Trial& t : data.trials()) {
    const Subject& subject = data.subjects()[t.subject];
    std::string prefix = subject.id + ",";
    append_number(prefix, subject.mass_kg);
    prefix += ",";
    prefix += to_string(t.task.activity);
    prefix += ",";
    if (t.task.activity == Activity::kWalk) {
      append_number(prefix, t.task.speed_mps);
      prefix += ",";
      append_number(prefix, t.task.incline_deg);
    } else {
      prefix += ",";
    }
    prefix += ",";
    for (std::size_t j = 0; j < t.stride_count(); ++j) {
      const auto col = static_cast<Eigen::Index>(j);
      for (std::size_t k = 0; k < kPhasePoints; ++k) {
        out += prefix;
        out += std::to_string(j + 1);
        out += ",";
        append_number(out, t.stride_duration_s[col]);
        out += ",";
        append_number(out, phase_at(k));
        for (Channel c : kAllChannels) {
          out += ",";
          if (t.has(c)) {
            append_number(
                out, to_file_unit(c, t.channels[index_of(c)](static_cast<Eigen::Index>(k), col)));
          }
        }
        out += "\n";
      }
    }
  }
  return out;
}

void write_csv(const Dataset& data, const std::filesystem::path& path) {
  write_file_atomically(path, to_csv(data));
}

}  // namespace legtune::data
