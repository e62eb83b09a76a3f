#include "semmap/runtime/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <string_view>

namespace semmap::runtime {

extern const std::string_view kEmbeddedProfilesXml;

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::mutex g_profiles_mutex;
bool g_profiles_loaded = false;
std::string g_profiles_source;

Locator_t udpv4_locator(const std::string& address) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, address);
  return locator;
}

// Applies dds.peers and dds.interfaces of the opt-in network profile.
void apply_network_settings(const DdsSettings& settings, fdds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  for (const std::string& peer : settings.peers) builtin.initialPeersList.push_back(udpv4_locator(peer));
  // The host itself is a peer too: without multicast, two processes of one host (a component in
  // its own process and the launcher) find each other only by announcing to their own addresses.
  if (settings.interfaces.empty()) {
    builtin.initialPeersList.push_back(udpv4_locator("127.0.0.1"));
    return;
  }
  for (const std::string& address : settings.interfaces) builtin.initialPeersList.push_back(udpv4_locator(address));
  builtin.metatrafficUnicastLocatorList.clear();
  for (const std::string& address : settings.interfaces) {
    builtin.metatrafficUnicastLocatorList.push_back(udpv4_locator(address));
  }
  for (auto& transport : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(transport)) {
      udp->interfaceWhiteList = settings.interfaces;
    }
  }
}

}  // namespace

void load_profiles(const DdsSettings& settings) {
  std::lock_guard<std::mutex> lock(g_profiles_mutex);
  const std::string source = settings.profiles_file.empty() ? "(embedded semmap_profiles.xml)" : settings.profiles_file;
  if (g_profiles_loaded) {
    if (source != g_profiles_source) {
      throw DdsError("DDS profiles already loaded from " + g_profiles_source + "; cannot also load " + source);
    }
    return;
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Fast DDS reads its own default files here; semmap only ever uses its named profiles.
  factory->load_profiles();
  const ReturnCode_t rc =
      settings.profiles_file.empty()
          ? factory->load_XML_profiles_string(kEmbeddedProfilesXml.data(), kEmbeddedProfilesXml.size())
          : factory->load_XML_profiles_file(settings.profiles_file);
  if (rc != ReturnCode_t::RETCODE_OK) throw DdsError(source + ": Fast DDS could not load these XML profiles");
  g_profiles_loaded = true;
  g_profiles_source = source;
}

Participant::Participant(const DdsSettings& settings, const std::string& name) {
  if (auto error = settings.Validate()) throw DdsError("dds." + error->field + ": " + error->rule);
  load_profiles(settings);
  domain_id_ = effective_domain_id(settings);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(settings.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no DDS participant profile named '" + settings.participant_profile + "'");
  }
  if (settings.participant_profile == "semmap_network") apply_network_settings(settings, qos);
  // Security rides on top of the profile's transports (semmap_local stays local).
  for (const auto& [key, value] : settings.security.fastdds_properties()) {
    qos.properties().properties().emplace_back(key, value);
  }
  qos.name(name);
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id_), qos);
  if (participant_ == nullptr) {
    const std::string security =
        settings.security.enabled()
            ? " and DDS Security (certificate " + settings.security.identity_certificate +
                  "; Fast DDS's log above may name the check that failed; when it names none, the "
                  "permissions' subject_name is not the certificate's subject in RFC 2253 order, "
                  "see docs/dds.md \"Security\")"
            : "";
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(domain_id_) + " with profile " +
                   settings.participant_profile + security);
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  // Writers and readers are deleted by their owners first; this removes what remains.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Publisher& Participant::publisher() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (publisher_ == nullptr) {
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (publisher_ == nullptr) throw DdsError("cannot create a DDS publisher");
  }
  return *publisher_;
}

fdds::Subscriber& Participant::subscriber() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (subscriber_ == nullptr) {
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (subscriber_ == nullptr) throw DdsError("cannot create a DDS subscriber");
  }
  return *subscriber_;
}

fdds::Topic& Participant::topic(const std::string& name, const fdds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw DdsError("topic " + name + " already has type " + it->second->get_type_name() + ", not " +
                     type.get_type_name());
    }
    return *it->second;
  }
  fdds::TypeSupport registered = type;
  if (participant_->register_type(registered) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register DDS type " + type.get_type_name());
  }
  fdds::Topic* topic = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create DDS topic " + name);
  topics_[name] = topic;
  return *topic;
}

}  // namespace semmap::runtime
