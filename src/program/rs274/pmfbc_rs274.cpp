// pmfbc_rs274: runs a part program through LinuxCNC's RS274NGC interpreter (librs274) and writes
// its moves and events as records (include/pmfbc_motion/program/canonical_records.hpp) on stdout.
// A process of its own: the interpreter keeps global state, embeds Python, and a program may loop
// for ever; the caller (program/part_program.hpp) bounds its time and output and kills it.
//
//   pmfbc_rs274 [--tool-table FILE] [--parameters FILE] [--start X Y Z] PROGRAM
//
// --start is where the axes are, in machine coordinates [m]; --parameters a LinuxCNC parameter
// (.var) file to start from (work offsets G54-G59.3, numbered parameters): copied, never written.
// Exit status 0: the program ran to its end; 1: an "error" record says why; 2: bad arguments.
#include <unistd.h>
#include <interp_base.hh>
#include <interp_return.hh>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "canon_world.hpp"

class EMC_TOOL_STAT;
int tool_mmap_creator(EMC_TOOL_STAT const* ptr, int random_toolchanger);
void tool_mmap_close();
int tooldata_load(const char* filename, char** ttcomments);

// What librs274 expects of the program that links it.
InterpBase* pinterp = nullptr;
int _task = 0;  // not LinuxCNC's task: no remapped codes
struct PyInittab {
  const char* name;
  void* (*init)();
};
PyInittab builtin_modules[] = {{nullptr, nullptr}};

namespace {

namespace rs = pmfbc_motion::rs274;

std::string scratch;  // the private directory: the tool table's map file, the parameter file

void cleanUp() {
  tool_mmap_close();
  if (scratch.empty()) return;
  for (const char* f : {"/.tool.mmap", "/rs274.var", "/rs274.var.bak"})
    std::remove((scratch + f).c_str());
  rmdir(scratch.c_str());
}

[[noreturn]] void fail(int line, const std::string& why) {
  std::string t = why;
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  std::printf("error %d %s\n", line, t.c_str());
  std::fflush(stdout);
  cleanUp();
  std::exit(1);
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "pmfbc_rs274: %s\nusage: pmfbc_rs274 [--tool-table FILE] [--parameters FILE] "
               "[--start X Y Z] PROGRAM\n",
               why);
  std::exit(2);
}

std::string program;  // as given

// The interpreter's own text for an error, with the text of the line (and the file, when it is
// not the program: a subroutine's).
std::string interpreterError(int status) {
  char text[LINELEN] = {};
  char line[LINELEN] = {};
  char file[LINELEN] = {};
  pinterp->error_text(status, text, sizeof text);
  pinterp->line_text(line, sizeof line);
  pinterp->file_name(file, sizeof file);
  std::string why = text[0] ? text : "interpreter error";
  if (file[0] && program != file) why = std::string("in ") + file + ": " + why;
  if (line[0]) why += " (" + std::string(line) + ")";
  return why;
}

bool copyFile(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  std::ofstream out(to, std::ios::binary);
  if (!in || !out) return false;
  out << in.rdbuf();
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  std::string tool_table, parameters;
  rs::Pose start;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--tool-table" && i + 1 < argc) {
      tool_table = argv[++i];
    } else if (a == "--parameters" && i + 1 < argc) {
      parameters = argv[++i];
    } else if (a == "--start" && i + 3 < argc) {
      char* end = nullptr;
      double* xyz[3] = {&start.x, &start.y, &start.z};
      for (double* v : xyz) {
        *v = std::strtod(argv[++i], &end) * 1e3;
        if (!end || *end) usage("--start: expected three numbers [m]");
      }
    } else if (!a.empty() && a[0] != '-' && program.empty()) {
      program = a;
    } else {
      usage(("unexpected argument " + a).c_str());
    }
  }
  if (program.empty()) usage("no program");

  char dir[] = "/tmp/pmfbc_rs274.XXXXXX";
  if (!mkdtemp(dir)) usage("cannot make a private directory in /tmp");
  scratch = dir;
  // The tool table's shared map goes to $HOME/.tool.mmap: here, never a running LinuxCNC's.
  setenv("HOME", dir, 1);
  unsetenv("INI_FILE_NAME");
  tool_mmap_creator(nullptr, 0);
  if (!tool_table.empty() && access(tool_table.c_str(), R_OK) != 0)
    fail(0, "--tool-table " + tool_table + ": cannot be read");
  if (!tool_table.empty() && tooldata_load(tool_table.c_str(), nullptr) != 0)
    fail(0, "--tool-table " + tool_table + ": not a LinuxCNC tool table");

  rs::CanonWorld& w = rs::world();
  w.parameter_file = scratch + "/rs274.var";
  if (!parameters.empty() && !copyFile(parameters, w.parameter_file))
    fail(0, "--parameters " + parameters + ": cannot be read");
  if (parameters.empty()) std::ofstream(w.parameter_file).flush();
  w.position = start;
  w.program = program;

  pinterp = makeInterp();
  if (!pinterp) fail(0, "LinuxCNC's interpreter could not be made");
  int status = pinterp->init();
  if (status != INTERP_OK) fail(0, "the interpreter did not start: " + interpreterError(status));
  status = pinterp->open(program.c_str());
  if (status != INTERP_OK) fail(0, interpreterError(status));
  for (;;) {
    status = pinterp->read();
    if (status == INTERP_ENDFILE) break;
    if (status != INTERP_OK && status != INTERP_EXECUTE_FINISH) {
      // LinuxCNC stops a program that has no M2, M30 or closing % with an error at its end,
      // after everything before has run: the same here, as the end of the program.
      char text[LINELEN] = {};
      pinterp->error_text(status, text, sizeof text);
      if (std::strstr(text, "File ended with no percent sign or program end")) {
        std::printf("event %d end the file ended without M2, M30 or %%\n",
                    pinterp->sequence_number());
        break;
      }
      fail(pinterp->sequence_number(), interpreterError(status));
    }
    status = pinterp->execute();
    if (!w.error.empty()) fail(pinterp->sequence_number(), w.error);
    if (status == INTERP_EXIT) break;
    if (status != INTERP_OK && status != INTERP_EXECUTE_FINISH)
      fail(pinterp->sequence_number(), interpreterError(status));
  }
  pinterp->close();
  std::fflush(stdout);
  cleanUp();
  return 0;
}
