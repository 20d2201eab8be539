#pragma once
/// Thin RAII layer over Fast DDS 2.9 for the planning service: one participant per
/// process role, topics named "gtamp/<cluster>/<name>", QoS from the XML profiles in
/// deploy/profiles/gtamp.xml (built in), typed readers that hand samples to a callback.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gtamp_ddsPubSubTypes.h"

namespace gtamp::service {

/// Where a process joins: DDS domain, participant profile and cluster (a topic prefix, so
/// that several clusters, e.g. embedded runs, can share a domain without seeing each other).
struct DdsConfig {
  int domain = 0;                    ///< 0..232 (Fast DDS port arithmetic)
  std::string profile = "loopback";  ///< one of kProfiles
  std::string cluster = "default";
  /// The process's DDS-Security identity (kSecurityFiles), for the secure profiles only.
  std::string security_dir;
};

/// The participant profiles: "loopback" (127.0.0.1 only), "lan" (every interface), and with
/// DDS-Security (authentication, access control, encryption; needs DdsConfig::security_dir)
/// "secure" (the lan transport) and "secure-loopback" (the loopback transport).
inline const std::vector<std::string> kProfiles = {"loopback", "lan", "secure", "secure-loopback"};
/// True for "secure" and "secure-loopback".
bool is_secure(const std::string& profile);
/// The files of a security directory, in this order: the CA certificate (identity and
/// permissions CA), the process's certificate, its private key, the signed governance and
/// the signed permissions documents.
inline const std::vector<std::string> kSecurityFiles = {"ca.pem", "cert.pem", "key.pem", "governance.p7s",
                                                        "permissions.p7s"};

/// Domain from $GTAMP_DOMAIN, profile from $GTAMP_DDS_PROFILE, cluster from $GTAMP_CLUSTER,
/// security directory from $GTAMP_SECURITY_DIR, each overriding the defaults above. Throws
/// InputError for a bad value.
DdsConfig config_from_environment();

/// QoS profile names of deploy/profiles/gtamp.xml.
inline constexpr const char* kStream = "gtamp_stream";
inline constexpr const char* kState = "gtamp_state";

namespace fdds = eprosima::fastdds::dds;

class Participant {
 public:
  /// Throws InputError for a bad profile or domain, a secure profile without a security
  /// directory or with a file of it missing, and a security directory given to a profile
  /// without security; std::runtime_error when Fast DDS refuses the participant (e.g. a
  /// certificate not signed by the CA, expired, or without a grant in the permissions).
  Participant(const DdsConfig& config, const std::string& role);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const DdsConfig& config() const { return config_; }
  /// The topic "gtamp/<cluster>/<name>" of `Envelope` (or `WorkerStatus` when `status`).
  fdds::Topic* topic(const std::string& name, bool status = false);
  fdds::Publisher* publisher() { return publisher_; }
  fdds::Subscriber* subscriber() { return subscriber_; }

 private:
  DdsConfig config_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
};

/// A data writer of T with a QoS profile; deleted with the object.
template <class T>
class Writer {
 public:
  Writer(Participant& p, const std::string& topic, const char* profile);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  /// False when Fast DDS refused the sample (e.g. blocked longer than the profile allows).
  bool write(const T& sample);
  /// Readers currently matched.
  int matched() const;
  /// Drops the instance of `key_sample`'s key from the writer's history.
  void unregister(const T& key_sample);

 private:
  Participant& participant_;
  fdds::DataWriter* writer_ = nullptr;
  mutable std::mutex mutex_;
};

/// A data reader of T whose valid samples go to `on_sample` (on a Fast DDS thread: keep
/// it short). Only valid samples are passed on: an instance's writers going away is not
/// reported (the master tells a gone worker by its status samples stopping).
template <class T>
class Reader : private fdds::DataReaderListener {
 public:
  Reader(Participant& p, const std::string& topic, const char* profile, std::function<void(T&&)> on_sample);
  ~Reader() override;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  int matched() const;

 private:
  void on_data_available(fdds::DataReader* reader) override;
  Participant& participant_;
  std::function<void(T&&)> on_sample_;
  fdds::DataReader* reader_ = nullptr;
};

using Envelope = gtamp::dds::Envelope;
using WorkerStatus = gtamp::dds::WorkerStatus;

extern template class Writer<Envelope>;
extern template class Writer<WorkerStatus>;
extern template class Reader<Envelope>;
extern template class Reader<WorkerStatus>;

/// Packs a Protobuf message into an envelope payload / unpacks it (false when it does not parse).
void set_payload(Envelope& e, const std::string& bytes);
std::string payload(const Envelope& e);

}  // namespace gtamp::service
