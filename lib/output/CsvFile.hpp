// postProcessing/<name>.csv of the utilities: header row, then rows; written under a temporary name and renamed,
// so that a failed or interrupted utility leaves the previous file intact.
#pragma once
#include <string>

namespace mmps {

// Writes caseDir/postProcessing/<name>.csv; returns its path. A failure is a SolverError naming the file.
// An existing <name>.csv with rows at times that are not written time directories is a function object's in-run
// record (e.g. the bubbles function's every 0.01 s), which a utility working from the written times cannot
// recompute: it is kept, the rows go to <name>_writtenTimes.csv instead, and a warning says so.
std::string writePostProcessingCsv(const std::string& caseDir, const std::string& name, const std::string& header,
                                   const std::string& rows);

} // namespace mmps
