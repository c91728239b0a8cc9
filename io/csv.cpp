// Numeric CSV tables with a header line (see csv.h).
#include "io/csv.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string_view>

#include "io/atomic_file.h"
#include "io/parse_error.h"
#include "io/text_reader.h"

// Format rules (reader and writer agree on them):
// - Cells are separated by commas; spaces and tabs around a cell are ignored.
// - A cell may be double-quoted ("a, b"); a doubled quote inside stands for one quote.
//   Quoted cells cannot span lines.
// - Line 1 is the header: every column needs a non-empty, unique name.
// - Every later line is one row with exactly as many cells as the header has columns.
//   Blank lines are allowed only at the end of the file (so that row r is always line r + 2).
// - A file holding only the header line is a valid table with zero rows. An empty file (or
//   one holding only blank lines) is an error: it has no header.
// - Numeric cells must be plain decimal numbers (digits, sign, '.', exponent); NaN,
//   infinities, hexadecimal and empty cells are errors.
// - A UTF-8 byte order mark before the header is skipped.

namespace motionlab {

namespace {

bool isBlank(std::string_view line) {
  return std::all_of(line.begin(), line.end(),
                     [](char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; });
}

std::string_view trim(std::string_view text) {
  size_t begin = 0;
  size_t end = text.size();
  while (begin < end && (text[begin] == ' ' || text[begin] == '\t')) ++begin;
  while (end > begin && (text[end - 1] == ' ' || text[end - 1] == '\t')) --end;
  return text.substr(begin, end - begin);
}

// Splits one line into cells (see the rules above).
std::vector<std::string> splitCells(const TextReader& reader, std::string_view line,
                                    int lineNumber) {
  std::vector<std::string> cells;
  size_t i = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::string cell;
    if (i < line.size() && line[i] == '"') {
      const size_t column = cells.size() + 1;
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell.push_back('"');
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        cell.push_back(line[i++]);
      }
      if (!closed)
        reader.fail(lineNumber, "cell " + std::to_string(column) + ": unterminated quoted text");
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',')
        reader.fail(lineNumber,
                    "cell " + std::to_string(column) + ": unexpected text after the closing quote");
    } else {
      const size_t comma = line.find(',', i);
      const size_t end = comma == std::string_view::npos ? line.size() : comma;
      cell = std::string(trim(line.substr(i, end - i)));
      i = end;
    }
    cells.push_back(std::move(cell));
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return cells;
}

std::string lowerCase(std::string_view text) {
  std::string result(text);
  for (char& c : result) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return result;
}

double parseNumber(const TextReader& reader, const std::string& cell, int lineNumber,
                   const std::string& column) {
  const std::string what = "column '" + column + "'";
  if (cell.empty()) reader.fail(lineNumber, "missing value in " + what);
  std::string bare = lowerCase(cell);
  if (!bare.empty() && (bare[0] == '+' || bare[0] == '-')) bare.erase(0, 1);
  if (bare == "nan" || bare == "inf" || bare == "infinity" || bare.rfind("nan(", 0) == 0)
    reader.fail(lineNumber, what + " value '" + cell +
                                "' is not a finite number (NaN and infinity are not allowed)");
  for (const char c : cell)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.' ||
          c == 'e' || c == 'E'))
      reader.fail(lineNumber, what + " value '" + cell + "' is not a number");
  return reader.toDouble(cell, lineNumber, what + " value");
}

// Quoted whenever the reader would otherwise change the text: commas and quotes, spaces and
// tabs at either end (trimmed), form feeds and vertical tabs (a line of them reads as blank),
// and a leading UTF-8 byte order mark (skipped at the start of the header).
std::string quoteIfNeeded(const std::string& name) {
  const bool needsQuotes = name.empty() || name.find_first_of(",\"\f\v") != std::string::npos ||
                           name.front() == ' ' || name.front() == '\t' || name.back() == ' ' ||
                           name.back() == '\t' || name.rfind("\xEF\xBB\xBF", 0) == 0;
  if (!needsQuotes) return name;
  std::string quoted = "\"";
  for (const char c : name) {
    if (c == '"') quoted.push_back('"');
    quoted.push_back(c);
  }
  quoted.push_back('"');
  return quoted;
}

}  // namespace

std::vector<std::string> CsvTable::numericColumns() const {
  const size_t first = std::min(textColumnNames.size(), columns.size());
  return std::vector<std::string>(columns.begin() + static_cast<std::ptrdiff_t>(first),
                                  columns.end());
}

CsvTable readCsv(const std::string& path, int textColumns) {
  if (textColumns < 0) throw std::invalid_argument("readCsv: textColumns must not be negative");
  const TextReader reader(path, /*allowEmpty=*/true);
  const std::vector<std::string>& lines = reader.lines();

  // Drop trailing blank lines; blank lines elsewhere are errors.
  size_t lineCount = lines.size();
  while (lineCount > 0 && isBlank(lines[lineCount - 1])) --lineCount;
  if (lineCount == 0) reader.fail(1, "empty CSV file: expected a header line of column names");

  std::string_view headerLine = lines[0];
  if (headerLine.substr(0, 3) == "\xEF\xBB\xBF") headerLine.remove_prefix(3);
  if (isBlank(headerLine)) reader.fail(1, "blank header line: expected column names");

  CsvTable table;
  table.columns = splitCells(reader, headerLine, 1);
  std::set<std::string> seen;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const std::string& name = table.columns[c];
    if (name.empty())
      reader.fail(1, "header column " + std::to_string(c + 1) + " has an empty name");
    if (!seen.insert(name).second) reader.fail(1, "header names column '" + name + "' twice");
  }
  const size_t columnCount = table.columns.size();
  if (static_cast<size_t>(textColumns) > columnCount)
    reader.fail(1, "expected at least " + std::to_string(textColumns) +
                       " leading text column(s), the header has " + std::to_string(columnCount) +
                       " column(s)");
  const size_t textCount = static_cast<size_t>(textColumns);
  table.textColumnNames.assign(table.columns.begin(),
                               table.columns.begin() + static_cast<std::ptrdiff_t>(textCount));
  const size_t numericCount = columnCount - textCount;

  const size_t rowCount = lineCount - 1;
  table.values.resize(static_cast<Eigen::Index>(rowCount), static_cast<Eigen::Index>(numericCount));
  table.text.reserve(rowCount);
  for (size_t r = 0; r < rowCount; ++r) {
    const int lineNumber = static_cast<int>(r) + 2;
    const std::string& line = lines[r + 1];
    if (isBlank(line)) reader.fail(lineNumber, "blank line inside the table");
    std::vector<std::string> cells = splitCells(reader, line, lineNumber);
    if (cells.size() != columnCount)
      reader.fail(lineNumber, "row has " + std::to_string(cells.size()) +
                                  " cell(s), the header has " + std::to_string(columnCount) +
                                  " column(s)");
    std::vector<std::string> text(
        std::make_move_iterator(cells.begin()),
        std::make_move_iterator(cells.begin() + static_cast<std::ptrdiff_t>(textCount)));
    for (size_t c = 0; c < numericCount; ++c)
      table.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          parseNumber(reader, cells[textCount + c], lineNumber, table.columns[textCount + c]);
    table.text.push_back(std::move(text));
  }
  return table;
}

namespace {

void checkColumnNames(const std::vector<std::string>& columns) {
  std::set<std::string> seen;
  for (const std::string& name : columns) {
    if (name.empty()) throw std::invalid_argument("writeCsv: empty column name");
    if (name.find_first_of("\r\n") != std::string::npos)
      throw std::invalid_argument("writeCsv: column name '" + name + "' contains a line break");
    if (!seen.insert(name).second)
      throw std::invalid_argument("writeCsv: column '" + name + "' named twice");
  }
}

void checkFinite(const std::vector<std::string>& valueColumns, const Eigen::MatrixXd& values) {
  for (Eigen::Index r = 0; r < values.rows(); ++r)
    for (Eigen::Index c = 0; c < values.cols(); ++c)
      if (!std::isfinite(values(r, c)))
        throw std::invalid_argument("writeCsv: row " + std::to_string(r + 1) + " column '" +
                                    valueColumns[static_cast<size_t>(c)] +
                                    "' is not a finite number");
}

// Writes header and rows; rowText is null or holds one leading text cell per row.
void writeTable(std::ostream& out, const std::vector<std::string>& columns,
                const Eigen::MatrixXd& values, const std::vector<std::string>* rowText) {
  std::string text;
  for (size_t c = 0; c < columns.size(); ++c) {
    if (c > 0) text.push_back(',');
    text += quoteIfNeeded(columns[c]);
  }
  text.push_back('\n');
  out << text;
  char buffer[64];
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    text.clear();
    if (rowText) {
      text += quoteIfNeeded((*rowText)[static_cast<size_t>(r)]);
      if (values.cols() > 0) text.push_back(',');
    }
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      if (c > 0) text.push_back(',');
      const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), values(r, c),
                                              std::chars_format::general, 17);
      if (error != std::errc()) throw std::runtime_error("writeCsv: cannot format a number");
      text.append(buffer, end);
    }
    text.push_back('\n');
    out << text;
  }
}

}  // namespace

void writeCsv(std::ostream& out, const std::vector<std::string>& columns,
              const Eigen::MatrixXd& values) {
  if (columns.empty())
    throw std::invalid_argument("writeCsv: a CSV table needs at least one column");
  if (static_cast<Eigen::Index>(columns.size()) != values.cols())
    throw std::invalid_argument("writeCsv: " + std::to_string(columns.size()) +
                                " column name(s) for " + std::to_string(values.cols()) +
                                " column(s) of values");
  checkColumnNames(columns);
  checkFinite(columns, values);
  writeTable(out, columns, values, nullptr);
}

void writeCsv(std::ostream& out, const std::vector<std::string>& columns,
              const Eigen::MatrixXd& values, const std::vector<std::string>& rowText) {
  if (static_cast<Eigen::Index>(columns.size()) != values.cols() + 1)
    throw std::invalid_argument("writeCsv: " + std::to_string(columns.size()) +
                                " column name(s) for one text column and " +
                                std::to_string(values.cols()) + " column(s) of values");
  if (static_cast<Eigen::Index>(rowText.size()) != values.rows())
    throw std::invalid_argument("writeCsv: " + std::to_string(rowText.size()) +
                                " text cell(s) for " + std::to_string(values.rows()) + " row(s)");
  checkColumnNames(columns);
  for (const std::string& cell : rowText)
    if (cell.find_first_of("\r\n") != std::string::npos)
      throw std::invalid_argument("writeCsv: text cell '" + cell + "' contains a line break");
  checkFinite(std::vector<std::string>(columns.begin() + 1, columns.end()), values);
  writeTable(out, columns, values, &rowText);
}

void writeCsvFile(const std::string& path, const std::vector<std::string>& columns,
                  const Eigen::MatrixXd& values) {
  writeFileAtomically(path, [&](std::ostream& out) { writeCsv(out, columns, values); });
}

void writeCsvFile(const std::string& path, const std::vector<std::string>& columns,
                  const Eigen::MatrixXd& values, const std::vector<std::string>& rowText) {
  writeFileAtomically(path, [&](std::ostream& out) { writeCsv(out, columns, values, rowText); });
}

}  // namespace motionlab
