// Registering a subcommand from its options struct (app/cli.h): a new option is one member with
// its default in the struct and one line in the struct's Bind function, and nothing else.

#include "app/cli.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "cosim/roi_planner.h"

namespace vfg::app {
namespace {

// A command as the product's are written: its options struct holds the defaults...
struct GreetOptions {
  std::string name = "world";
  int times = 2;  // the option this test adds: a member with its default...
  std::optional<cosim::RoiMode> roi;
  bool fail = false;
};

// ...and one function binds the command line to the struct's members.
void BindGreetOptions(CLI::App* cmd, GreetOptions* o) {
  cmd->add_option("name", o->name, "Who to greet")->capture_default_str();
  // ...and its one line here.
  cmd->add_option("--times", o->times, "Greetings")->check(CLI::Range(1, 9))->capture_default_str();
  AddEnumOption(cmd, "--roi", &o->roi, "A mode");
  cmd->add_flag("--fail", o->fail, "Throw a vfg::Error");
}

// The command's result encodes what it was given (times * 10 + the roi code + 1, or 0).
int GreetCommand(const GreetOptions& o) {
  if (o.fail) throw vfg::Error("greet: told to fail");
  return o.times * 10 + (o.roi ? EnumCode(*o.roi) + 1 : 0) + (o.name == "world" ? 0 : 100);
}

// Parses `args` with a fresh `test greet` command tree; returns ParseAndRun's exit code.
int Greet(std::vector<std::string> args, std::string* help = nullptr) {
  CLI::App app{"test"};
  app.require_subcommand(1);
  CommandRun chosen;
  CLI::App* greet = AddCommand(app, "greet", "Greets", BindGreetOptions, GreetCommand, &chosen);
  if (help != nullptr) *help = greet->help();
  args.insert(args.begin(), "test");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return ParseAndRun(app, chosen, static_cast<int>(argv.size()), argv.data());
}

TEST(CliTest, DefaultsComeFromTheOptionsStruct) {
  std::string help;
  EXPECT_EQ(Greet({"greet"}, &help), 20);
  EXPECT_NE(help.find("--times INT:INT in [1 - 9]=2"), std::string::npos) << help;
  EXPECT_NE(help.find("name TEXT=world"), std::string::npos) << help;
}

TEST(CliTest, AnAddedOptionParsesIntoItsMember) {
  EXPECT_EQ(Greet({"greet", "--times", "7"}), 70);
  EXPECT_EQ(Greet({"greet", "--times=3", "you"}), 130);
}

TEST(CliTest, EnumOptionsReadTheEnumsNameTable) {
  EXPECT_EQ(Greet({"greet", "--roi", "off"}), 20 + EnumCode(cosim::RoiMode::kOff) + 1);
  EXPECT_EQ(Greet({"greet", "--roi", "auto"}), 20 + EnumCode(cosim::RoiMode::kAuto) + 1);
  std::string help;
  Greet({"greet"}, &help);
  EXPECT_NE(help.find("--roi TEXT:{auto,off}"), std::string::npos) << help;
}

TEST(CliTest, BadInputAndCommandErrorsExitWithTwo) {
  EXPECT_EQ(Greet({"greet", "--times", "0"}), 2);
  EXPECT_EQ(Greet({"greet", "--roi", "on"}), 2);
  EXPECT_EQ(Greet({"greet", "--no-such-option"}), 2);
  EXPECT_EQ(Greet({"gret"}), 2);  // an unknown subcommand
  EXPECT_EQ(Greet({"greet", "--fail"}), 2);
}

}  // namespace
}  // namespace vfg::app
