// `mirage plot`: a line chart from a CSV file (one panel per y column, rows grouped into series
// by the values of other columns), drawn as the learning curve is.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "client/commands/commands.h"
#include "client/commands/common_options.h"
#include "client/render/image_file.h"
#include "client/render/line_chart.h"
#include "core/common/atomic_file.h"

namespace mirage::client {
namespace {

struct PlotCommandOptions {
  std::string csv;
  std::string x;
  std::string y;
  std::string series;
  std::string title;
  std::string x_label;
  std::string y_label;
  std::string out;
  bool log_x = false;
  int width = 1000;
  int height = 600;
};

// A CSV file: the header's column names and the data rows with their line numbers.
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;
};

// The fields of one CSV line: separated by commas, optionally "quoted" (with "" for a quote),
// surrounding spaces trimmed.
std::vector<std::string> SplitCsvLine(absl::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted && c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
      fields.back() += '"';
      ++k;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  for (std::string& f : fields) f = std::string(absl::StripAsciiWhitespace(f));
  return fields;
}

// Reads 'path': the first non-blank line is the header, blank lines are skipped and every row
// must have the header's number of fields.
absl::StatusOr<CsvTable> ReadCsv(const std::string& path) {
  absl::StatusOr<std::string> text = common::ReadFile(path);
  if (!text.ok()) return absl::InvalidArgumentError(text.status().message());
  CsvTable table;
  table.path = path;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(*text, '\n')) {
    ++line_number;
    if (absl::StripAsciiWhitespace(line).empty()) continue;
    std::vector<std::string> fields = SplitCsvLine(line);
    if (table.header.empty()) {
      table.header = std::move(fields);
      continue;
    }
    if (fields.size() != table.header.size()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", line_number, ": expected ",
                                                     table.header.size(), " fields, got ",
                                                     fields.size()));
    }
    table.rows.push_back(std::move(fields));
    table.lines.push_back(line_number);
  }
  if (table.header.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": no header (the file is empty)"));
  }
  if (table.rows.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": no rows after the header (", absl::StrJoin(table.header, ","), ")"));
  }
  return table;
}

// The index of column 'name' (named by the option 'flag' in errors).
absl::StatusOr<size_t> ColumnIndex(const CsvTable& table, const std::string& name,
                                   const char* flag) {
  const auto it = std::find(table.header.begin(), table.header.end(), name);
  if (it == table.header.end()) {
    return absl::InvalidArgumentError(absl::StrCat(table.path, ": no column '", name, "' (", flag,
                                                   "); the columns are ",
                                                   absl::StrJoin(table.header, ", ")));
  }
  return static_cast<size_t>(it - table.header.begin());
}

// The columns of a comma-separated 'list' (none for an empty list).
absl::StatusOr<std::vector<size_t>> ColumnIndices(const CsvTable& table, const std::string& list,
                                                  const char* flag) {
  std::vector<size_t> indices;
  if (list.empty()) return indices;
  for (absl::string_view name : absl::StrSplit(list, ',')) {
    absl::StatusOr<size_t> k =
        ColumnIndex(table, std::string(absl::StripAsciiWhitespace(name)), flag);
    if (!k.ok()) return k.status();
    indices.push_back(*k);
  }
  return indices;
}

// The finite number in column 'column' of data row 'row'.
absl::StatusOr<double> Number(const CsvTable& table, size_t row, size_t column) {
  const std::string& text = table.rows[row][column];
  double value = 0.0;
  if (!absl::SimpleAtod(text, &value) || !std::isfinite(value)) {
    return absl::InvalidArgumentError(absl::StrCat(table.path, ":", table.lines[row], ": column '",
                                                   table.header[column], "': '", text,
                                                   "' is not a finite number"));
  }
  return value;
}

// The series of the rows: each distinct combination of the values of 'series' columns, in the
// order of first appearance of each column's values (so the first column varies slowest).
// 'row_series[k]' is row k's series; a series' label joins its values with spaces.
struct SeriesKeys {
  std::vector<std::vector<int>> keys;  // per series: each column's value index
  std::vector<std::string> labels;
  std::vector<size_t> row_series;
  std::vector<int> values_per_column;
};

SeriesKeys GroupRows(const CsvTable& table, const std::vector<size_t>& series) {
  std::vector<std::map<std::string, int>> value_index(series.size());
  std::vector<std::vector<int>> row_keys;
  for (const std::vector<std::string>& row : table.rows) {
    std::vector<int> key;
    for (size_t c = 0; c < series.size(); ++c) {
      auto [it, added] = value_index[c].emplace(row[series[c]], value_index[c].size());
      key.push_back(it->second);
    }
    row_keys.push_back(std::move(key));
  }
  SeriesKeys out;
  std::map<std::vector<int>, size_t> order;
  for (const std::vector<int>& key : row_keys) order.emplace(key, 0);
  for (auto& [key, index] : order) {
    index = out.keys.size();
    out.keys.push_back(key);
  }
  for (const std::vector<int>& key : row_keys) out.row_series.push_back(order[key]);
  for (size_t s = 0; s < out.keys.size(); ++s) {
    const std::vector<std::string>& first_row =
        table.rows[std::find(out.row_series.begin(), out.row_series.end(), s) -
                   out.row_series.begin()];
    std::vector<std::string> parts;
    for (size_t c : series) parts.push_back(first_row[c]);
    out.labels.push_back(absl::StrJoin(parts, " "));
  }
  for (const auto& m : value_index) out.values_per_column.push_back(static_cast<int>(m.size()));
  return out;
}

// Colours and dashes: when the last series column has two values, they are told apart by solid
// and dashed lines and the colour follows the other columns; otherwise each series has its own
// colour.
void StyleSeries(const SeriesKeys& keys, std::vector<render::LineSeries>* series) {
  const bool dash = !keys.values_per_column.empty() && keys.values_per_column.back() == 2;
  const bool by_prefix = dash && keys.values_per_column.size() >= 2;
  std::map<std::vector<int>, int> colours;
  for (size_t s = 0; s < series->size(); ++s) {
    std::vector<int> key = keys.keys[s];
    if (by_prefix) key.pop_back();
    (*series)[s].colour = colours.emplace(key, static_cast<int>(colours.size())).first->second;
    (*series)[s].dashed = dash && keys.keys[s].back() == 1;
  }
}

// One panel per y column, with the y labels of 'y_labels' (one for all, or one per column).
absl::StatusOr<std::vector<render::LinePanel>> BuildPanels(
    const CsvTable& table, const PlotCommandOptions& o, const std::vector<std::string>& y_labels) {
  absl::StatusOr<size_t> x = ColumnIndex(table, o.x, "--x");
  if (!x.ok()) return x.status();
  absl::StatusOr<std::vector<size_t>> ys = ColumnIndices(table, o.y, "--y");
  if (!ys.ok()) return ys.status();
  absl::StatusOr<std::vector<size_t>> series = ColumnIndices(table, o.series, "--series");
  if (!series.ok()) return series.status();
  const SeriesKeys keys = GroupRows(table, *series);
  std::vector<render::LinePanel> panels;
  for (size_t p = 0; p < ys->size(); ++p) {
    render::LinePanel panel;
    panel.y_label =
        y_labels.empty() ? table.header[(*ys)[p]] : y_labels[y_labels.size() == 1 ? 0 : p];
    panel.series.resize(keys.keys.size());
    for (size_t s = 0; s < keys.keys.size(); ++s) panel.series[s].label = keys.labels[s];
    StyleSeries(keys, &panel.series);
    for (size_t r = 0; r < table.rows.size(); ++r) {
      absl::StatusOr<double> xv = Number(table, r, *x);
      if (!xv.ok()) return xv.status();
      absl::StatusOr<double> yv = Number(table, r, (*ys)[p]);
      if (!yv.ok()) return yv.status();
      if (o.log_x && *xv <= 0.0) {
        return absl::InvalidArgumentError(absl::StrCat(table.path, ":", table.lines[r],
                                                       ": column '", o.x, "': ", *xv,
                                                       " cannot be shown on a log x axis"));
      }
      render::LineSeries& line = panel.series[keys.row_series[r]];
      line.x.push_back(*xv);
      line.y.push_back(*yv);
    }
    panels.push_back(std::move(panel));
  }
  return panels;
}

// Checks that need no file first (so a bad option never costs a read), then draws.
int RunPlot(const PlotCommandOptions& o) {
  if (absl::StatusOr<render::ImageFormat> f = render::ImageFormatForPath(o.out); !f.ok()) {
    return ReportError("plot", f.status());
  }
  for (int side : {o.width, o.height}) {
    if (side < render::kMinLineChartPx || side > render::kMaxImagePx) {
      return ReportError("plot",
                         absl::InvalidArgumentError(absl::StrCat(
                             "--width and --height must be in [", render::kMinLineChartPx, ", ",
                             render::kMaxImagePx, "], got ", o.width, " x ", o.height)));
    }
  }
  const size_t y_count = std::vector<std::string>(absl::StrSplit(o.y, ',')).size();
  std::vector<std::string> y_labels;
  if (!o.y_label.empty()) y_labels = absl::StrSplit(o.y_label, ',');
  if (y_labels.size() > 1 && y_labels.size() != y_count) {
    return ReportError("plot", absl::InvalidArgumentError(absl::StrCat(
                                   "--y-label has ", y_labels.size(), " labels for ", y_count,
                                   " --y columns (give one, or one per column)")));
  }
  absl::StatusOr<CsvTable> table = ReadCsv(o.csv);
  if (!table.ok()) return ReportError("plot", table.status());
  absl::StatusOr<std::vector<render::LinePanel>> panels = BuildPanels(*table, o, y_labels);
  if (!panels.ok()) return ReportError("plot", panels.status());
  render::LineChartOptions options;
  options.width_px = o.width;
  options.height_px = o.height;
  options.title = o.title;
  options.x_label = o.x_label.empty() ? o.x : o.x_label;
  options.log_x = o.log_x;
  options.note = absl::StrCat(o.csv, ": ", table->rows.size(), " rows");
  if (absl::Status s = render::RenderLineChart(o.out, *panels, options); !s.ok()) {
    return ReportError("plot", s);
  }
  const size_t series = panels->front().series.size();
  std::printf("wrote %s (%zu panel%s, %zu series, %zu rows)\n", o.out.c_str(), panels->size(),
              panels->size() == 1 ? "" : "s", series, table->rows.size());
  return 0;
}

}  // namespace

void RegisterPlot(CLI::App* app, int* exit_code) {
  auto options = std::make_shared<PlotCommandOptions>();
  CLI::App* cmd = app->add_subcommand(
      "plot",
      "Draw a line chart of a CSV file to PNG or SVG: one panel per --y column against --x,\n"
      "rows grouped into series by the values of the --series columns (each a line with\n"
      "markers, sorted by x; when the last --series column has two values they are drawn\n"
      "solid and dashed). Bad input exits 2 and writes nothing.");
  cmd->add_option("--csv", options->csv, "The CSV file; its first line is the header")->required();
  cmd->add_option("--x", options->x, "The x column")->required();
  cmd->add_option("--y", options->y, "The y columns, comma-separated: one panel each")->required();
  cmd->add_option("--series", options->series,
                  "Columns whose values group the rows into series, comma-separated");
  cmd->add_option("--title", options->title, "The picture's title");
  cmd->add_option("--x-label", options->x_label, "The x axis title (default: the x column)");
  cmd->add_option("--y-label", options->y_label,
                  "The y axis title: one for every panel, or one per --y column, "
                  "comma-separated (default: the column names)");
  cmd->add_flag("--log-x", options->log_x, "Log-scale x axis (x must be positive)");
  cmd->add_option("--width", options->width, "Picture width, px (100 to 32767)")
      ->capture_default_str();
  cmd->add_option("--height", options->height, "Picture height, px (100 to 32767)")
      ->capture_default_str();
  cmd->add_option("--out,-o", options->out, "Output picture (.png or .svg)")->required();
  cmd->callback([options, exit_code] { *exit_code = RunPlot(*options); });
}

}  // namespace mirage::client
