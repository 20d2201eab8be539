#include "gtamp/service/submission_check.hpp"

#include <google/protobuf/descriptor.h>

#include <cmath>
#include <string>
#include <vector>

#include "gtamp/core/error.hpp"

namespace gtamp::service {
namespace {

namespace pb = google::protobuf;

bool is_budget(const std::string& name) {
  auto ends_with = [&](const std::string& suffix) {
    return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return name == "budget_s" || ends_with("_budget_s") || ends_with("_timeout_s");
}

void check_number(double v, const std::string& name, const std::string& path, const std::string& source) {
  if (!std::isfinite(v)) throw InputError(source, path, "must be a finite number, got " + number_text(v));
  if (is_budget(name)) {
    if (v < 0 || v > kMaxBudgetS)
      throw InputError(source, path,
                       "a time budget must be in [0, " + number_text(kMaxBudgetS) + "] s, got " + number_text(v));
    return;
  }
  if (std::abs(v) > kMaxSubmissionNumber)
    throw InputError(source, path, "must be within +-" + number_text(kMaxSubmissionNumber) + ", got " + number_text(v));
}

std::string map_key(const pb::Message& entry) {
  const pb::Descriptor* d = entry.GetDescriptor();
  const pb::FieldDescriptor* key = d->FindFieldByName("key");
  if (!key) return "?";
  const pb::Reflection* r = entry.GetReflection();
  if (key->cpp_type() == pb::FieldDescriptor::CPPTYPE_STRING) return r->GetString(entry, key);
  if (key->cpp_type() == pb::FieldDescriptor::CPPTYPE_INT32) return std::to_string(r->GetInt32(entry, key));
  if (key->cpp_type() == pb::FieldDescriptor::CPPTYPE_INT64) return std::to_string(r->GetInt64(entry, key));
  return "?";
}

void walk(const pb::Message& m, const std::string& prefix, const std::string& source) {
  const pb::Reflection* r = m.GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  r->ListFields(m, &fields);
  for (const pb::FieldDescriptor* f : fields) {
    const std::string path = prefix.empty() ? f->name() : prefix + "." + f->name();
    const auto type = f->cpp_type();
    if (f->is_map()) {
      const pb::FieldDescriptor* value = f->message_type()->FindFieldByName("value");
      for (int i = 0; i < r->FieldSize(m, f); ++i) {
        const pb::Message& entry = r->GetRepeatedMessage(m, f, i);
        const pb::Reflection* er = entry.GetReflection();
        const std::string entry_path = path + "." + map_key(entry);
        if (value->cpp_type() == pb::FieldDescriptor::CPPTYPE_DOUBLE)
          check_number(er->GetDouble(entry, value), f->name(), entry_path, source);
        else if (value->cpp_type() == pb::FieldDescriptor::CPPTYPE_FLOAT)
          check_number(er->GetFloat(entry, value), f->name(), entry_path, source);
        else if (value->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE)
          walk(er->GetMessage(entry, value), entry_path, source);
      }
      continue;
    }
    if (f->is_repeated()) {
      for (int i = 0; i < r->FieldSize(m, f); ++i) {
        const std::string item = path + "[" + std::to_string(i) + "]";
        if (type == pb::FieldDescriptor::CPPTYPE_DOUBLE)
          check_number(r->GetRepeatedDouble(m, f, i), f->name(), item, source);
        else if (type == pb::FieldDescriptor::CPPTYPE_FLOAT)
          check_number(r->GetRepeatedFloat(m, f, i), f->name(), item, source);
        else if (type == pb::FieldDescriptor::CPPTYPE_MESSAGE)
          walk(r->GetRepeatedMessage(m, f, i), item, source);
      }
      continue;
    }
    if (type == pb::FieldDescriptor::CPPTYPE_DOUBLE)
      check_number(r->GetDouble(m, f), f->name(), path, source);
    else if (type == pb::FieldDescriptor::CPPTYPE_FLOAT)
      check_number(r->GetFloat(m, f), f->name(), path, source);
    else if (type == pb::FieldDescriptor::CPPTYPE_MESSAGE)
      walk(r->GetMessage(m, f), path, source);
  }
}

}  // namespace

void check_submission_numbers(const google::protobuf::Message& message, const std::string& source) {
  walk(message, "", source);
}

}  // namespace gtamp::service
