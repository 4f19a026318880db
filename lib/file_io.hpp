// Bytes to and from a path, where "-" is stdin / stdout, and the one way every tool commits its
// output: a temporary file beside the target, renamed on success, so that a failed or killed
// run leaves no partial file (and its temporaries are removed, by a signal handler or by the
// next writer of the same target).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace sj {

// All bytes of a file or of stdin ("-"). Throws NoInputError / DataError (empty).
std::vector<unsigned char> read_all(const std::string& path);
// Name used in messages: the path, or "<stdin>" / "<stdout>".
std::string display_name(const std::string& path, bool output = false);

// Atomic write (temporary name + rename), or stdout for "-"; checks every write and
// the final close. `binary` names a binary format ("HDF5", "GSD"; "" for text): such output is
// refused on a terminal. An existing device or pipe (/dev/null, a FIFO) is written in place.
void write_output(const std::string& path, const void* bytes, size_t size, const std::string& binary);

// Several outputs of one run committed together (a particle file and its side tables):
// every file is written under a temporary name beside its target, then stdout parts are
// written, then the files are renamed into place. A failure before the renames leaves every
// target as it was (an existing file is neither replaced nor removed).
struct OutputPart {
  std::string path;  // "-" for stdout
  std::string bytes;
  std::string binary;  // the binary format ("HDF5", "GSD"), refused on a terminal; "" for text
};
void write_outputs(const std::vector<OutputPart>& parts);

}  // namespace sj
