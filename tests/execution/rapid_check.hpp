#pragma once
// A small RAPID syntax checker for the exporter's tests. It knows the subset the exporter
// writes (module-level data declarations, PROCs of plain statements), not full RAPID.
#include <string>
#include <vector>

namespace gtamp::test {

/// Problems found in `module` ("line 12: ..."); empty when it passes. Checks: one MODULE ..
/// ENDMODULE, PROC/ENDPROC balance, statements end with ';', declarations
/// `CONST|VAR|PERS <type> <ident>[{n}] [:= <value>];` with balanced brackets, identifiers
/// legal (<= 32 chars), the targets of MoveAbsJ and the arguments of WaitSyncTask
/// declared, every jointtarget with 6 robax numbers within [lower_deg, upper_deg] (when
/// given) and 6 extax numbers.
std::vector<std::string> check_rapid(const std::string& module, const std::vector<double>& lower_deg = {},
                                     const std::vector<double>& upper_deg = {});

}  // namespace gtamp::test
