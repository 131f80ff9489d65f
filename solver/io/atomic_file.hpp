#pragma once
// Output files appear whole or not at all: written to a temporary name beside the target,
// then renamed over it (rename is atomic within a file system), so an interrupted run never
// leaves a half-written file that a resumed run or a reader would trust.

#include <string>
#include <string_view>

namespace spa::io {

// Throws std::runtime_error naming the file when it cannot be written.
void write_file_atomically(const std::string& path, std::string_view content);

// The temporary name of path for this process: PATH.tmp.HOST.PID, so that processes on
// different hosts of a shared file system (Slurm tasks) never write the same temporary.
std::string temporary_path(const std::string& path);

}  // namespace spa::io
