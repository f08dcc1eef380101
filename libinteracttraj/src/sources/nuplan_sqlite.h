// Internal to the nuPlan reader: a read-only SQLite connection and prepared statements that
// turn every SQLite failure into an itraj::Error naming the file (and the table / column).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace itraj::sources::nuplan_detail {

/// A connection opened with SQLITE_OPEN_READONLY: nothing is ever written to the file (no
/// indexes, no journal). Throws itraj::Error when the file is missing or is not a SQLite
/// database.
class Db {
 public:
  /// `kind` names the file in messages, e.g. "nuPlan log database" or "nuPlan map GeoPackage".
  Db(const std::string& path, const std::string& kind);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  [[nodiscard]] sqlite3* handle() const { return db_; }
  [[nodiscard]] const std::string& path() const { return path_; }

  [[nodiscard]] bool has_table(const std::string& table) const;
  /// Column names of `table` (empty when it does not exist).
  [[nodiscard]] std::vector<std::string> columns(const std::string& table) const;
  [[nodiscard]] bool has_column(const std::string& table, const std::string& column) const;
  /// Throws, naming the file, the table and the first missing column, unless `table` exists and
  /// has every column in `required`. `schema` names what was expected (e.g. "the nuPlan log
  /// schema").
  void require(const std::string& table, const std::vector<std::string>& required, const std::string& schema) const;
  /// True when some index of `table` has `column` as its first column (so lookups by it are
  /// cheap).
  [[nodiscard]] bool has_index_on(const std::string& table, const std::string& column) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

/// A prepared statement. Columns are 0-based, parameters 1-based (SQLite's convention).
class Stmt {
 public:
  Stmt(const Db& db, const std::string& sql);
  ~Stmt();
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  /// Advances to the next row; false when done. Throws on an SQLite error.
  bool step();
  void reset();
  void bind_blob(int index, const std::string& bytes);
  void bind_text(int index, const std::string& text);

  [[nodiscard]] bool is_null(int col) const;
  [[nodiscard]] bool is_blob(int col) const;
  [[nodiscard]] int64_t int64(int col) const;
  [[nodiscard]] double real(int col) const;
  /// real(col), or `fallback` when the value is NULL.
  [[nodiscard]] double real_or(int col, double fallback) const;
  [[nodiscard]] std::string text(int col) const;
  [[nodiscard]] std::string blob(int col) const;
  [[nodiscard]] const uint8_t* blob_data(int col) const;
  [[nodiscard]] size_t blob_size(int col) const;

 private:
  const Db& db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
};

/// Lower-case hex of raw bytes ("\xab\x01" -> "ab01").
[[nodiscard]] std::string to_hex(const std::string& bytes);
/// Bytes of a hex string (either case); false when `hex` is empty, odd-length or not hex.
[[nodiscard]] bool from_hex(const std::string& hex, std::string* bytes);

}  // namespace itraj::sources::nuplan_detail
