#pragma once
// Shared test helpers: the real-data folder, temporary folders, and running the CLI.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace articulate::test {

/// The shared real-data folder: $ARTICULATE_DATA, else ../shared/data beside the source tree.
/// Empty when neither exists.
std::filesystem::path data_root();

/// data_root() / relative, or empty when it does not exist.
std::filesystem::path data_path(const std::string& relative);

/// Skips the current test when the real-data item is absent.
#define ARTICULATE_REQUIRE_DATA(var, relative)                                   \
    const std::filesystem::path var = ::articulate::test::data_path(relative);   \
    if (var.empty()) GTEST_SKIP() << "real data '" << relative << "' not found"

/// A fresh folder under the system temp directory, removed with its contents on destruction.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

struct CommandResult {
    int exit_code = -1;
    std::string out;  ///< stdout
    std::string err;  ///< stderr
};

/// Runs the articulate executable with the given arguments (no shell quoting needed).
CommandResult run_cli(const std::vector<std::string>& args);

void write_text(const std::filesystem::path& path, const std::string& text);
std::string read_text(const std::filesystem::path& path);

}  // namespace articulate::test
