#include "common/test_support.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace articulate::test {

namespace fs = std::filesystem;

fs::path data_root() {
    if (const char* env = std::getenv("ARTICULATE_DATA"); env && *env) {
        return fs::is_directory(env) ? fs::path(env) : fs::path();
    }
    const fs::path beside = fs::path(ARTICULATE_SOURCE_DIR) / ".." / "shared" / "data";
    return fs::is_directory(beside) ? fs::canonical(beside) : fs::path();
}

fs::path data_path(const std::string& relative) {
    const fs::path root = data_root();
    if (root.empty()) return {};
    const fs::path p = root / relative;
    return fs::exists(p) ? p : fs::path();
}

TempDir::TempDir() {
    static std::atomic<int> counter{0};
    const std::string name = "articulate-test-" + std::to_string(::getpid()) + "-" +
                             std::to_string(counter++);
    path_ = fs::temp_directory_path() / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
}

CommandResult run_cli(const std::vector<std::string>& args) {
    // Captures stdout and stderr in files: simpler and deadlock-free compared to two pipes.
    TempDir tmp;
    const fs::path out = tmp / "stdout", err = tmp / "stderr";
    CommandResult result;
    const pid_t pid = ::fork();
    if (pid == 0) {
        std::vector<char*> argv;
        std::string exe = ARTICULATE_CLI_PATH;
        argv.push_back(exe.data());
        std::vector<std::string> copy = args;
        for (std::string& a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        if (!std::freopen(out.c_str(), "w", stdout) || !std::freopen(err.c_str(), "w", stderr))
            ::_exit(127);
        ::execv(exe.c_str(), argv.data());
        ::_exit(127);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = read_text(out);
    result.err = read_text(err);
    return result;
}

void write_text(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream f(path, std::ios::binary);
    f << text;
}

std::string read_text(const fs::path& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

}  // namespace articulate::test
