// postProcessing/<name>.csv of the utilities: header row, then rows; written under a temporary name and renamed,
// so that a failed or interrupted utility leaves the previous file intact.
#pragma once
#include <string>

namespace mmps {

// Writes caseDir/postProcessing/<name>.csv; returns its path. A failure is a SolverError naming the file.
// An existing <name>.csv with rows at times that are not written time directories is a function object's in-run
// record (e.g. the bubbles function's every 0.01 s), which a utility working from the written times cannot
// recompute: it is kept, the rows go to <name>_writtenTimes.csv instead, and a warning says so. An existing file
// with rows at written times that these rows do not cover (a utility's earlier run on all times, this one with
// -time) is kept too: the rows go to <name>_<first time>[-<last time>].csv.
std::string writePostProcessingCsv(const std::string& caseDir, const std::string& name, const std::string& header,
                                   const std::string& rows);

// A free name for keeping `path` aside when a restart from an earlier time supersedes it: path.superseded, or
// path.superseded.2, .3, ... where those are taken (the solver's later time directories, an in-run record's rows).
std::string supersededName(const std::string& path);

// A restart from an earlier time drops the rows after it from an in-run record (postProcessing/<name>.csv): the file
// as it was is copied to supersededName(file) first, and the log says so. A failure is a SolverError naming the file.
void keepSupersededRows(const std::string& file, long droppedRows);

} // namespace mmps
