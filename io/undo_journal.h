#pragma once
// Undo journal: makes every flush of a run file all-or-nothing for a killed
// writer. HDF5 rewrites its metadata in place when it flushes; a process
// killed in the middle of that leaves a file whose structures disagree (and
// frames flushed long before unreadable). The writer's file driver (POSIX
// I/O, as HDF5's sec2) therefore copies the bytes a write is about to
// overwrite, of the state the last completed flush left, to `<file>.undo`
// first; commit() after a completed flush empties the journal. A reader that
// finds a non-empty journal and no live writer writes the saved bytes back:
// the file is again exactly what the last completed flush left. Private to io/.
//
//   h5::Handle fapl = undo_journal::file_access();  // writer: H5Fcreate(..., fapl)
//   H5Fflush(file, H5F_SCOPE_GLOBAL); undo_journal::commit(file);
//   undo_journal::recover(path);                    // reader, before H5Fopen
#include <filesystem>

#include "io/h5.h"

namespace hopperflow::io::undo_journal {

// `<file>.undo`
std::filesystem::path journal_path(const std::filesystem::path& file);

// A file access property list with the journaling driver.
h5::Handle file_access();

// After a successful H5Fflush of a file opened with file_access(): its state
// now is what a killed writer leaves. Throws Error (context `ctx`) on failure.
void commit(hid_t file, const std::string& ctx);

// Removes the journal of a closed file (missing: nothing to do).
void remove(const std::filesystem::path& file);

enum class Recovery { nothing_to_do, restored, writer_running };
// If `file` has a non-empty journal and no writer holds the file: writes the
// saved bytes back (the last completed flush's state) and removes the journal.
// writer_running: a live writer is in the middle of a flush. Throws Error if
// the file cannot be restored (no write access).
Recovery recover(const std::filesystem::path& file);

// True if a process holds the writer's lock on `file` (a running hopper run).
bool writer_running(const std::filesystem::path& file);

}  // namespace hopperflow::io::undo_journal
