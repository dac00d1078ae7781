#include "quell/command_line.hpp"

#include <filesystem>
#include <iostream>

#include "quell/exit_codes.hpp"
#include "quell/version.hpp"

namespace quell {

std::optional<int> parse_command_line(const std::string& program, CLI::App& app, int argc, char** argv) {
  // Named as the binary is (quell-plant), whatever name the messages use.
  const std::string binary = argc > 0 ? std::filesystem::path(argv[0]).filename().string() : program;
  app.set_version_flag("--version", version_text(binary), "print the version and the commit it is built from");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  return std::nullopt;
}

}  // namespace quell
