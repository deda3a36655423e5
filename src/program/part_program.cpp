#include "pmfbc_motion/program/part_program.hpp"

#include <cstdio>
#include <sstream>

#include "pmfbc_motion/program/child_process.hpp"
#include "pmfbc_motion/program/scratch_file.hpp"

namespace pmfbc_motion {

std::vector<std::string> interpreterCommand(const InterpreterOptions& interpreter,
                                            const Eigen::Vector3d& start, const std::string& file) {
  std::vector<std::string> argv = {interpreter.interpreter};
  if (!interpreter.tool_table.empty())
    argv.insert(argv.end(), {"--tool-table", interpreter.tool_table});
  if (!interpreter.parameters.empty())
    argv.insert(argv.end(), {"--parameters", interpreter.parameters});
  char at[3][32];
  for (int i = 0; i < 3; ++i) std::snprintf(at[i], sizeof at[i], "%.17g", start[i]);
  argv.insert(argv.end(), {"--start", at[0], at[1], at[2], file});
  return argv;
}

PartProgram interpretProgram(const std::string& program, const ProgramOptions& options,
                             const InterpreterOptions& interpreter) {
  const ScratchFile file(program);
  if (file.path().empty())
    throw ProgramError(options.label, 0, "cannot write the program to a private file in /tmp");
  const std::vector<std::string> argv = interpreterCommand(interpreter, options.start, file.path());
  const ChildResult r =
      runChild(argv, interpreter.directory, interpreter.timeout, interpreter.max_output);
  if (!r.failure.empty())
    throw ProgramError(
        options.label, 0,
        "the interpreter (" + interpreter.interpreter + ") did not run: " + r.failure);
  if (r.timed_out)
    throw ProgramError(options.label, 0,
                       "the interpreter ran longer than " + std::to_string(interpreter.timeout) +
                           " s (a loop that does not end?)");
  if (r.output_limited)
    throw ProgramError(options.label, 0,
                       "the program makes more than " +
                           std::to_string(interpreter.max_output >> 20) + " MiB of moves");
  if (r.signal != 0)
    throw ProgramError(options.label, 0,
                       "the interpreter stopped on signal " + std::to_string(r.signal) + ": " +
                           firstLines(r.err, 3));
  std::istringstream records(r.out);
  PartProgram p = readCanonical(records, options);  // an error record throws here
  if (r.exit_status != 0)
    throw ProgramError(options.label, 0,
                       "the interpreter failed (exit " + std::to_string(r.exit_status) +
                           "): " + firstLines(r.err, 3));
  return p;
}

}  // namespace pmfbc_motion
