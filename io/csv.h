#pragma once
// Numeric CSV tables: one header line of column names, then one row per record.
#include <Eigen/Core>
#include <ostream>
#include <string>
#include <vector>

namespace motionlab {

struct CsvTable {
  std::vector<std::string> columns;
  // Leading text columns (for example a "trial" column), stored per row; the numeric block
  // holds the remaining columns.
  std::vector<std::string> textColumnNames;
  std::vector<std::vector<std::string>> text;  // text[row][k]
  Eigen::MatrixXd values;
  std::vector<std::string> numericColumns() const;
};

// textColumns: how many leading columns are text. Every other cell must be a finite number;
// otherwise ParseError with file and line.
CsvTable readCsv(const std::string& path, int textColumns = 0);
// Full precision (17 significant digits), header line first.
void writeCsv(std::ostream& out, const std::vector<std::string>& columns,
              const Eigen::MatrixXd& values);
void writeCsvFile(const std::string& path, const std::vector<std::string>& columns,
                  const Eigen::MatrixXd& values);  // atomic
// The same with one leading text column (for example the sequence each row belongs to):
// columns.size() == values.cols() + 1 and rowText.size() == values.rows().
void writeCsv(std::ostream& out, const std::vector<std::string>& columns,
              const Eigen::MatrixXd& values, const std::vector<std::string>& rowText);
void writeCsvFile(const std::string& path, const std::vector<std::string>& columns,
                  const Eigen::MatrixXd& values,
                  const std::vector<std::string>& rowText);  // atomic

}  // namespace motionlab
