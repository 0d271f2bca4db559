// The URDF importer's entry points: the document read once (well-formed XML, a <robot>
// root, the overlay and the joints' document order), the model through urdfdom, then the
// MJCF writer (mjcf_writer.cpp). Errors are prefixed with the file or source name.
#include "trajsim/model/urdf_import.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include "trajsim/io/input_file.hpp"
#include "mjcf_writer.hpp"
#include "urdf_overlay.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

// collects urdfdom's first error message instead of printing it
class ErrorCapture final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/, int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

Result<urdf::ModelInterfaceSharedPtr> parse_urdf(const std::string& text) {
  // console_bridge's handler is global: one parse at a time
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  ErrorCapture capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  std::string thrown;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    thrown = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  // urdfdom logs some errors (a mass that is not a number) yet returns a model: refuse it
  if (model && capture.first_error.empty()) return model;
  std::string reason = !thrown.empty() ? thrown : capture.first_error;
  if (reason.empty()) reason = "rejected by urdfdom";
  while (!reason.empty() && std::isspace(static_cast<unsigned char>(reason.back()))) reason.pop_back();
  return Error{"invalid URDF: " + reason};
}

}  // namespace

Result<MjcfModel> import_urdf_string(const std::string& urdf, const std::string& base_dir, const std::string& source) {
  // well-formed XML with a <robot> root, read once for the overlay and the joint order
  TiXmlDocument doc;
  doc.Parse(urdf.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    return Error{source + ": malformed XML at line " + std::to_string(doc.ErrorRow()) + ", column " +
                 std::to_string(doc.ErrorCol()) + ": " + doc.ErrorDesc()};
  }
  const TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr || robot->ValueStr() != "robot") {
    return Error{source + ": root element is <" + (robot ? robot->ValueStr() : std::string()) + ">, expected <robot>"};
  }
  auto overlay = detail::parse_overlay(robot);
  if (!overlay) return in_context(source, overlay.error());
  std::map<std::string, int> joint_order;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
    if (const char* name = j->Attribute("name")) joint_order.emplace(name, static_cast<int>(joint_order.size()));
  }

  // the model through urdfdom, then MJCF
  auto model = parse_urdf(urdf);
  if (!model) return in_context(source, model.error());
  auto mjcf = detail::write_mjcf(**model, std::move(*overlay), base_dir.empty() ? fs::path(".") : fs::path(base_dir),
                                 std::move(joint_order));
  if (!mjcf) return in_context(source, mjcf.error());
  return mjcf;
}

Result<MjcfModel> import_urdf_file(const std::string& path) {
  auto text = read_input_file(path, kMaxRobotFileBytes, "URDF file");
  if (!text) return text.error();
  return import_urdf_string(*text, fs::path(path).parent_path().string(), path);
}

}  // namespace trajsim::sim
