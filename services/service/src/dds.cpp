#include "gtamp/service/dds.hpp"

#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "gtamp/core/error.hpp"

namespace gtamp::service {

extern const char* const kEmbeddedProfiles;  // deploy/profiles/gtamp.xml, generated at build time

namespace {

/// Fast DDS's own log goes to the "dds" spdlog logger.
class SpdlogConsumer final : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    using K = eprosima::fastdds::dds::Log::Kind;
    // Fast DDS warns about routine things (e.g. unmatching at shutdown): debug level here.
    const auto level = entry.kind == K::Error ? spdlog::level::warn : spdlog::level::debug;
    spdlog::log(level, "[dds {}] {}", entry.context.category ? entry.context.category : "", entry.message);
  }
};

void load_profiles_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    using eprosima::fastdds::dds::Log;
    spdlog::default_logger();
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
    // Fast DDS logs from its own thread, which outlives main(). Exit handlers run in reverse
    // order of registration, so this one runs while spdlog's registry and Fast DDS's log (both
    // made above) still exist: it drains the log and stops its thread before they go.
    std::atexit([] {
      Log::Flush();
      Log::ClearConsumers();
      Log::KillThread();
    });
    Log::SetVerbosity(Log::Kind::Warning);
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    std::string xml = kEmbeddedProfiles;
    if (const char* path = std::getenv("GTAMP_DDS_PROFILES")) {
      std::ifstream in(path);
      if (!in) throw InputError(path, "GTAMP_DDS_PROFILES", "cannot read the profiles file");
      std::stringstream ss;
      ss << in.rdbuf();
      xml = ss.str();
    }
    if (factory->load_XML_profiles_string(xml.c_str(), xml.size()) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("Fast DDS refused the XML profiles");
  });
}

int parse_int(const char* text, const char* name) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (!end || *end || v < 0 || v > 232)
    throw InputError(name, "value", std::string("'") + text + "' is not a domain id 0..232");
  return static_cast<int>(v);
}

/// Checks that every file of the security directory is readable and adds the DDS-Security
/// properties (builtin PKI-DH, Access-Permissions, AES-GCM-GMAC) to `qos`.
void add_security(fdds::DomainParticipantQos& qos, const DdsConfig& config) {
  namespace fs = std::filesystem;
  if (config.security_dir.empty())
    throw InputError(
        "dds", "security",
        "profile '" + config.profile +
            "' needs a security directory (--security DIR or GTAMP_SECURITY_DIR) holding ca.pem, "
            "cert.pem, key.pem, governance.p7s and permissions.p7s (deploy/security/gtamp-certs makes it)");
  std::error_code ec;
  const fs::path dir = fs::absolute(config.security_dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError(config.security_dir, "security", "is not a directory");
  std::vector<std::string> uri;
  for (const auto& name : kSecurityFiles) {
    const fs::path f = dir / name;
    if (!fs::is_regular_file(f))
      throw InputError(f.string(), "security", "missing: the security directory needs " + name);
    if (!std::ifstream(f)) throw InputError(f.string(), "security", "cannot be read (permissions?)");
    uri.push_back("file://" + f.lexically_normal().string());
  }
  auto& props = qos.properties().properties();
  auto set = [&](const std::string& name, const std::string& value) { props.emplace_back(name, value); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", uri[0]);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri[1]);
  set("dds.sec.auth.builtin.PKI-DH.private_key", uri[2]);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri[0]);
  set("dds.sec.access.builtin.Access-Permissions.governance", uri[3]);
  set("dds.sec.access.builtin.Access-Permissions.permissions", uri[4]);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

bool is_secure(const std::string& profile) { return profile == "secure" || profile == "secure-loopback"; }

DdsConfig config_from_environment() {
  DdsConfig c;
  if (const char* d = std::getenv("GTAMP_DOMAIN")) c.domain = parse_int(d, "GTAMP_DOMAIN");
  if (const char* p = std::getenv("GTAMP_DDS_PROFILE")) c.profile = p;
  if (const char* k = std::getenv("GTAMP_CLUSTER")) c.cluster = k;
  if (const char* s = std::getenv("GTAMP_SECURITY_DIR")) c.security_dir = s;
  return c;
}

namespace {

/// A type support whose getKey() runs one call at a time. fastddsgen's getKey() serializes the
/// key into one buffer of the type object, which every writer of the type in the participant
/// shares; two threads writing at once (the embedded cluster's workers publishing their
/// status) would mix their keys (ThreadSanitizer reported the race). getKey() calls nothing
/// back, so the lock cannot deadlock.
template <typename Generated>
class SerialKeys : public Generated {
 public:
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override {
    std::lock_guard lock(mutex_);
    return Generated::getKey(data, handle, force_md5);
  }

 private:
  std::mutex mutex_;
};

}  // namespace

Participant::Participant(const DdsConfig& config, const std::string& role) : config_(config) {
  load_profiles_once();
  if (config.domain < 0 || config.domain > 232)
    throw InputError("dds", "domain", std::to_string(config.domain) + " is not a domain id 0..232");
  if (std::find(kProfiles.begin(), kProfiles.end(), config.profile) == kProfiles.end())
    throw InputError("dds", "profile",
                     "'" + config.profile + "' is not a profile (loopback, lan, secure, secure-loopback)");
  const bool secure = is_secure(config.profile);
  if (!secure && !config.security_dir.empty())
    throw InputError(config.security_dir, "security",
                     "a security directory is given but profile '" + config.profile +
                         "' has no security (use secure or secure-loopback, or unset GTAMP_SECURITY_DIR)");
  // Fast DDS 2.9 aborts (an assertion in SecurityManager::encode_rtps_message) when a Discovery
  // Server client has DDS-Security: refuse the combination instead.
  if (const char* ds = std::getenv("ROS_DISCOVERY_SERVER"); secure && ds && *ds)
    throw InputError("ROS_DISCOVERY_SERVER", "environment",
                     "profile '" + config.profile + "' cannot use a Discovery Server ('" + ds +
                         "'): Fast DDS 2.9 aborts with DDS-Security as a Discovery Server client; unset it (the "
                         "secure profiles discover by multicast, or over 127.0.0.1 for secure-loopback)");
  // The secure profiles are the plain ones (transport, discovery, leases) plus the security plugins.
  const std::string base = config.profile == "secure"            ? "lan"
                           : config.profile == "secure-loopback" ? "loopback"
                                                                 : config.profile;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("gtamp_" + base, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("the DDS profiles have no participant profile gtamp_" + base);
  if (secure) add_security(qos, config);
  participant_ = factory->create_participant(config.domain, qos);
  if (!participant_) {
    fdds::Log::Flush();  // Fast DDS's reasons (e.g. a certificate check) first
    throw std::runtime_error("Fast DDS refused a participant for " + role + " on domain " +
                             std::to_string(config.domain) +
                             (secure ? " with the security files of " + config.security_dir +
                                           " (Fast DDS does not say which check failed: cert.pem must be signed by "
                                           "ca.pem and within its dates, governance.p7s and permissions.p7s S/MIME "
                                           "documents signed by ca.pem, and permissions.p7s must hold a grant whose "
                                           "subject_name is cert.pem's subject; see deploy/README.md)"
                                     : ""));
  }
  fdds::TypeSupport(new SerialKeys<gtamp::dds::EnvelopePubSubType>()).register_type(participant_);
  fdds::TypeSupport(new SerialKeys<gtamp::dds::WorkerStatusPubSubType>()).register_type(participant_);
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("Fast DDS refused a publisher or subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic(const std::string& name, bool status) {
  std::lock_guard lock(mutex_);
  const std::string full = "gtamp/" + config_.cluster + "/" + name;
  auto& t = topics_[full];
  if (!t) {
    t = participant_->create_topic(full, status ? "gtamp::dds::WorkerStatus" : "gtamp::dds::Envelope",
                                   fdds::TOPIC_QOS_DEFAULT);
    if (!t)
      throw std::runtime_error("Fast DDS refused the topic " + full +
                               (is_secure(config_.profile) ? " (this identity's permissions do not name it)" : ""));
  }
  return t;
}

template <class T>
Writer<T>::Writer(Participant& p, const std::string& topic, const char* profile) : participant_(p) {
  writer_ = p.publisher()->create_datawriter_with_profile(p.topic(topic, std::is_same_v<T, WorkerStatus>), profile);
  if (!writer_)
    throw std::runtime_error(
        "Fast DDS refused a writer on " + topic +
        (is_secure(p.config().profile) ? " (this identity's permissions do not allow publishing it)" : ""));
}

template <class T>
Writer<T>::~Writer() {
  participant_.publisher()->delete_datawriter(writer_);
}

template <class T>
bool Writer<T>::write(const T& sample) {
  std::lock_guard lock(mutex_);
  return writer_->write(const_cast<T*>(&sample));
}

template <class T>
int Writer<T>::matched() const {
  fdds::PublicationMatchedStatus s;
  writer_->get_publication_matched_status(s);
  return s.current_count;
}

template <class T>
void Writer<T>::unregister(const T& key_sample) {
  std::lock_guard lock(mutex_);
  writer_->unregister_instance(const_cast<T*>(&key_sample), fdds::HANDLE_NIL);
}

template <class T>
Reader<T>::Reader(Participant& p, const std::string& topic, const char* profile, std::function<void(T&&)> on_sample)
    : participant_(p), on_sample_(std::move(on_sample)) {
  reader_ =
      p.subscriber()->create_datareader_with_profile(p.topic(topic, std::is_same_v<T, WorkerStatus>), profile, this);
  if (!reader_)
    throw std::runtime_error(
        "Fast DDS refused a reader on " + topic +
        (is_secure(p.config().profile) ? " (this identity's permissions do not allow subscribing to it)" : ""));
}

template <class T>
Reader<T>::~Reader() {
  reader_->set_listener(nullptr);
  participant_.subscriber()->delete_datareader(reader_);
}

template <class T>
int Reader<T>::matched() const {
  fdds::SubscriptionMatchedStatus s;
  reader_->get_subscription_matched_status(s);
  return s.current_count;
}

template <class T>
void Reader<T>::on_data_available(fdds::DataReader* reader) {
  T sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    try {
      on_sample_(std::move(sample));
    } catch (const std::exception& e) {  // a handler must never take the DDS thread down
      spdlog::error("dds: dropped a sample on {}: {}", reader->get_topicdescription()->get_name(), e.what());
    }
    sample = T();
  }
}

template class Writer<Envelope>;
template class Writer<WorkerStatus>;
template class Reader<Envelope>;
template class Reader<WorkerStatus>;

void set_payload(Envelope& e, const std::string& bytes) { e.payload().assign(bytes.begin(), bytes.end()); }

std::string payload(const Envelope& e) { return std::string(e.payload().begin(), e.payload().end()); }

}  // namespace gtamp::service
