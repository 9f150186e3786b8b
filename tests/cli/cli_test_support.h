#pragma once

// Helpers shared by the tests of the `stiction` command: reading and writing
// files, splitting output, and running the real binary with a bounded time.

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace stiction::cli::test_support {

// The largest |a − b| over every cell of two tables (io::CsvTable: `rows` of
// doubles) of the same shape (NaN in both counts as equal; NaN in one is
// infinitely different). The tables' columns and row counts are the caller's
// to check first. A template, so that this header needs no library.
template <typename Table>
double MaxAbsDifference(const Table& a, const Table& b) {
  double worst = 0.0;
  for (std::size_t r = 0; r < a.rows.size() && r < b.rows.size(); ++r) {
    for (std::size_t c = 0; c < a.rows[r].size() && c < b.rows[r].size(); ++c) {
      const double x = a.rows[r][c];
      const double y = b.rows[r][c];
      if (std::isnan(x) && std::isnan(y)) continue;
      const double d = std::abs(x - y);
      worst = std::isnan(d) ? HUGE_VAL : std::max(worst, d);
      if (worst == HUGE_VAL) return worst;
    }
  }
  return worst;
}

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::stringstream buffer;
  buffer << stream.rdbuf();
  return buffer.str();
}

inline void WriteFile(const std::filesystem::path& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

/// The cells of one Markdown table row "| a | b |", trimmed.
inline std::vector<std::string> Cells(const std::string& row) {
  std::vector<std::string> cells;
  std::size_t start = row.find('|');
  while (start != std::string::npos) {
    const std::size_t end = row.find('|', start + 1);
    if (end == std::string::npos) break;
    std::string cell = row.substr(start + 1, end - start - 1);
    cell.erase(0, cell.find_first_not_of(' '));
    cell.erase(cell.find_last_not_of(' ') + 1);
    cells.push_back(cell);
    start = end;
  }
  return cells;
}

inline std::string ShellQuote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

struct RunResult {
  int exit_code{-1};
  std::string out;
  std::string err;
};

/// Runs `binary ARGS...` under `timeout`, stdout and stderr to files in `dir`,
/// and collects its exit code and output.
inline RunResult RunProgram(const std::string& binary, const std::filesystem::path& dir,
                            const std::vector<std::string>& args, int timeout_s) {
  const std::filesystem::path out = dir / "stdout.txt";
  const std::filesystem::path err = dir / "stderr.txt";
  std::string command = "timeout " + std::to_string(timeout_s) + " " + ShellQuote(binary);
  for (const std::string& arg : args) command += " " + ShellQuote(arg);
  command += " >" + ShellQuote(out.string()) + " 2>" + ShellQuote(err.string()) + " </dev/null";
  const int status = std::system(command.c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadFile(out);
  result.err = ReadFile(err);
  return result;
}

}  // namespace stiction::cli::test_support
