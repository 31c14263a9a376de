#include <fstream>
#include <sstream>
#include <unistd.h>

#include "articulate/core/error.hpp"
#include "articulate/io/model_io.hpp"

namespace articulate::io {

namespace fs = std::filesystem;

nlohmann::json read_json_file(const fs::path& path) {
    if (!fs::exists(path)) throw InputError(path.string(), "file not found");
    if (fs::is_directory(path)) throw InputError(path.string(), "is a folder, expected a JSON file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path.string(), "cannot be opened for reading");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    if (text.find_first_not_of(" \t\r\n") == std::string::npos)
        throw InputError(path.string(), "empty file, expected JSON");
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw InputError(path.string(), "malformed JSON at byte " + std::to_string(e.byte) +
                                            ": " + std::string(e.what()));
    }
}

void write_text_file_atomic(const fs::path& path, const std::string& text) {
    if (!path.parent_path().empty()) fs::create_directories(path.parent_path());
    const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error(tmp.string() + ": cannot be opened for writing");
        out << text;
        out.flush();
        if (!out) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw std::runtime_error(path.string() + ": write failed (disk full?)");
        }
    }
    fs::rename(tmp, path);
}

}  // namespace articulate::io
