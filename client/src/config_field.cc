#include "svc/client/config_field.h"

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace svc {
namespace {

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string known_fields() {
  std::string names;
  const auto* d = v1::EnvConfig::descriptor();
  for (int i = 0; i < d->field_count(); ++i) names += (i ? ", " : "") + d->field(i)->name();
  return names + ", map_file";
}

[[noreturn]] void bad_value(const std::string& name, const std::string& value,
                            const std::string& expected) {
  throw std::invalid_argument("config." + name + ": '" + value + "' is not " + expected);
}

// "rooms" matches GENERATOR_ROOMS, "next_step" AUTORESET_MODE_NEXT_STEP: a value's name is
// its enum's prefix, then the short name.
const google::protobuf::EnumValueDescriptor* find_enum_value(
    const google::protobuf::EnumDescriptor* e, const std::string& text) {
  const std::string want = upper(trim(text));
  if (want.empty()) return nullptr;
  if (const auto* v = e->FindValueByName(want)) return v;
  for (int i = 0; i < e->value_count(); ++i) {
    const std::string& name = e->value(i)->name();
    if (name.size() > want.size() &&
        name.compare(name.size() - want.size(), want.size(), want) == 0 &&
        name[name.size() - want.size() - 1] == '_') {
      return e->value(i);
    }
  }
  int number = 0;
  const auto [end, ec] = std::from_chars(want.data(), want.data() + want.size(), number);
  if (ec == std::errc() && end == want.data() + want.size()) return e->FindValueByNumber(number);
  return nullptr;
}

std::string enum_choices(const google::protobuf::EnumDescriptor* e) {
  std::string s;
  for (int i = 0; i < e->value_count(); ++i) s += (i ? ", " : "") + e->value(i)->name();
  return "one of " + s;
}

}  // namespace

void set_config_field(v1::EnvConfig& config, const std::string& name, const std::string& value) {
  if (name == "map_file") {
    // A directory opens as a stream and reads as nothing: said here, not as an empty map.
    std::error_code ec;
    if (std::filesystem::is_directory(value, ec))
      throw std::invalid_argument("config.map_file: '" + value + "' is a directory, not a map");
    std::ifstream in(value, std::ios::binary);
    if (!in) throw std::invalid_argument("config.map_file: cannot read '" + value + "'");
    std::stringstream bytes;
    bytes << in.rdbuf();
    std::string map = bytes.str();
    if (map.empty()) throw std::invalid_argument("config.map_file: '" + value + "' is empty");
    config.set_map_data(std::move(map));
    if (!config.has_generator()) config.set_generator(v1::GENERATOR_FILE);
    return;
  }
  const auto* field = v1::EnvConfig::descriptor()->FindFieldByName(name);
  if (!field) {
    throw std::invalid_argument("unknown configuration field '" + name +
                                "'; known: " + known_fields());
  }
  const auto* reflection = config.GetReflection();
  const std::string text = trim(value);
  using google::protobuf::FieldDescriptor;
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_UINT32: {
      std::uint64_t v = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || ec != std::errc() || end != text.data() + text.size() ||
          v > std::numeric_limits<std::uint32_t>::max()) {
        bad_value(name, value, "a whole number from 0 to 4294967295");
      }
      reflection->SetUInt32(&config, field, static_cast<std::uint32_t>(v));
      return;
    }
    case FieldDescriptor::CPPTYPE_DOUBLE: {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size()) bad_value(name, value, "a number");
      reflection->SetDouble(&config, field, v);
      return;
    }
    case FieldDescriptor::CPPTYPE_ENUM: {
      const auto* v = find_enum_value(field->enum_type(), value);
      if (!v) bad_value(name, value, enum_choices(field->enum_type()));
      reflection->SetEnum(&config, field, v);
      return;
    }
    case FieldDescriptor::CPPTYPE_STRING:
      reflection->SetString(&config, field, value);
      return;
    default:
      throw std::invalid_argument("config." + name + " cannot be set from text");
  }
}

v1::AutoresetMode parse_autoreset_mode(const std::string& value) {
  const auto* v = find_enum_value(v1::AutoresetMode_descriptor(), value);
  if (!v) bad_value("autoreset", value, enum_choices(v1::AutoresetMode_descriptor()));
  return static_cast<v1::AutoresetMode>(v->number());
}

}  // namespace svc
