#pragma once
// Writing a result file so that a reader never sees half of it: the text goes to
// "<file>.tmp" in the same folder, is flushed to disk, and then replaces <file> by rename(2),
// which is atomic on POSIX file systems. On any failure (a full disk, a folder that is not
// writable) the temporary file is removed and std::runtime_error names the file and the
// reason; <file> itself is then left as it was.
#include <filesystem>
#include <string_view>

namespace kosmodyn::sim {

void write_file_atomically(const std::filesystem::path& file, std::string_view text);

/// The temporary name write_file_atomically uses for `file` ("<file>.tmp").
std::filesystem::path temporary_path_for(const std::filesystem::path& file);

}  // namespace kosmodyn::sim
