#include "nuplan_sqlite.h"

#include <sqlite3.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "interacttraj/core/error.h"

namespace itraj::sources::nuplan_detail {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Table names come from our own code; quoting keeps PRAGMA arguments safe anyway.
std::string quoted(const std::string& name) {
  std::string q = "\"";
  for (char c : name) {
    q += c;
    if (c == '"') q += '"';
  }
  return q + "\"";
}

}  // namespace

Db::Db(const std::string& path, const std::string& kind) : path_(path) {
  std::error_code ec;
  ITRAJ_CHECK(std::filesystem::is_regular_file(path, ec), "%s: no such file (expected a %s)", path.c_str(),
              kind.c_str());
  const int rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    ITRAJ_FAIL("%s: cannot open the %s read-only: %s", path.c_str(), kind.c_str(), msg.c_str());
  }
  // SQLite opens lazily: the first read of the schema is where "file is not a database" shows.
  const int probe = sqlite3_exec(db_, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr);
  if (probe != SQLITE_OK) {
    const std::string msg = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    ITRAJ_FAIL("%s: not a SQLite database (expected a %s): %s", path.c_str(), kind.c_str(), msg.c_str());
  }
}

Db::~Db() { sqlite3_close(db_); }

bool Db::has_table(const std::string& table) const {
  Stmt s(*this, "SELECT 1 FROM sqlite_master WHERE type IN ('table', 'view') AND lower(name) = lower(?1)");
  s.bind_text(1, table);
  return s.step();
}

std::vector<std::string> Db::columns(const std::string& table) const {
  std::vector<std::string> cols;
  Stmt s(*this, "PRAGMA table_info(" + quoted(table) + ")");
  while (s.step()) cols.push_back(s.text(1));
  return cols;
}

bool Db::has_column(const std::string& table, const std::string& column) const {
  const std::string want = lower(column);
  for (const auto& c : columns(table))
    if (lower(c) == want) return true;
  return false;
}

void Db::require(const std::string& table, const std::vector<std::string>& required, const std::string& schema) const {
  ITRAJ_CHECK(has_table(table), "%s: no table '%s' (expected %s)", path_.c_str(), table.c_str(), schema.c_str());
  std::vector<std::string> have = columns(table);
  for (auto& c : have) c = lower(c);
  for (const auto& col : required) {
    ITRAJ_CHECK(std::find(have.begin(), have.end(), lower(col)) != have.end(),
                "%s: table '%s' has no column '%s' (expected %s)", path_.c_str(), table.c_str(), col.c_str(),
                schema.c_str());
  }
}

bool Db::has_index_on(const std::string& table, const std::string& column) const {
  std::vector<std::string> indexes;
  {
    Stmt s(*this, "PRAGMA index_list(" + quoted(table) + ")");
    while (s.step()) indexes.push_back(s.text(1));
  }
  const std::string want = lower(column);
  for (const auto& idx : indexes) {
    Stmt s(*this, "PRAGMA index_info(" + quoted(idx) + ")");
    // Rows come in index-column order; the first row's seqno is 0.
    if (s.step() && s.int64(0) == 0 && !s.is_null(2) && lower(s.text(2)) == want) return true;
  }
  return false;
}

Stmt::Stmt(const Db& db, const std::string& sql) : db_(db), sql_(sql) {
  const int rc = sqlite3_prepare_v2(db.handle(), sql.c_str(), -1, &stmt_, nullptr);
  ITRAJ_CHECK(rc == SQLITE_OK, "%s: SQL error: %s (in: %s)", db.path().c_str(), sqlite3_errmsg(db.handle()),
              sql.c_str());
}

Stmt::~Stmt() { sqlite3_finalize(stmt_); }

bool Stmt::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  ITRAJ_CHECK(rc == SQLITE_DONE, "%s: SQL error: %s (in: %s)", db_.path().c_str(), sqlite3_errmsg(db_.handle()),
              sql_.c_str());
  return false;
}

void Stmt::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

void Stmt::bind_blob(int index, const std::string& bytes) {
  sqlite3_bind_blob(stmt_, index, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT);
}

void Stmt::bind_text(int index, const std::string& text) {
  sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
}

bool Stmt::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
bool Stmt::is_blob(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_BLOB; }
int64_t Stmt::int64(int col) const { return sqlite3_column_int64(stmt_, col); }
double Stmt::real(int col) const { return sqlite3_column_double(stmt_, col); }
double Stmt::real_or(int col, double fallback) const { return is_null(col) ? fallback : real(col); }

std::string Stmt::text(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  const int n = sqlite3_column_bytes(stmt_, col);
  return p != nullptr ? std::string(reinterpret_cast<const char*>(p), static_cast<size_t>(n)) : std::string();
}

std::string Stmt::blob(int col) const {
  const void* p = sqlite3_column_blob(stmt_, col);
  const int n = sqlite3_column_bytes(stmt_, col);
  return p != nullptr ? std::string(static_cast<const char*>(p), static_cast<size_t>(n)) : std::string();
}

const uint8_t* Stmt::blob_data(int col) const { return static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, col)); }

size_t Stmt::blob_size(int col) const { return static_cast<size_t>(sqlite3_column_bytes(stmt_, col)); }

std::string to_hex(const std::string& bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (unsigned char b : bytes) {
    out += kDigits[b >> 4];
    out += kDigits[b & 0xf];
  }
  return out;
}

bool from_hex(const std::string& hex, std::string* bytes) {
  if (hex.empty() || hex.size() % 2 != 0) return false;
  auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (size_t i = 0; i < hex.size(); i += 2) {
    const int hi = nibble(hex[i]), lo = nibble(hex[i + 1]);
    if (hi < 0 || lo < 0) return false;
    out += static_cast<char>((hi << 4) | lo);
  }
  *bytes = std::move(out);
  return true;
}

}  // namespace itraj::sources::nuplan_detail
