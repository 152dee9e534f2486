// postProcessing/<name>.csv of the utilities: header row, then rows; written under a temporary name and renamed,
// so that a failed or interrupted utility leaves the previous file intact.
#pragma once
#include <string>

namespace mmps {

// Writes caseDir/postProcessing/<name>.csv; returns its path. A failure is a SolverError naming the file.
std::string writePostProcessingCsv(const std::string& caseDir, const std::string& name, const std::string& header,
                                   const std::string& rows);

} // namespace mmps
