#include "msl/common/node.hpp"

#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h>
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cstdlib>
#include <cstring>
#include <ctime>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "msl/common/peer_watch.hpp"
#include "msl/common/ros_time.hpp"

namespace msl::runtime {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

template <class EndpointQos>
void apply(const Qos& q, EndpointQos& qos) {
  qos.reliability().kind = q.reliability == Reliability::kReliable ? dds::RELIABLE_RELIABILITY_QOS
                                                                   : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = q.durability == Durability::kTransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                      : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = static_cast<int32_t>(q.depth);
  // Sequences (images) vary in size: grow the preallocated samples instead of sizing them for the worst case.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // Data-sharing pools can block a writer behind a slow reader and outlive a killed process in /dev/shm.
  qos.data_sharing().off();
}

}  // namespace

void apply_qos(const Qos& qos, dds::DataWriterQos* out) { apply(qos, *out); }
void apply_qos(const Qos& qos, dds::DataReaderQos* out) { apply(qos, *out); }

std::string enclave_of(const NodeOptions& o) {
  return o.enclave.empty() ? qualified_name(o.ns, "/" + o.name) : o.enclave;
}

void resolve_security(NodeOptions* o) {
  const security::Settings settings = o->security ? *o->security : security::settings_from_environment();
  o->resolved_security = security::resolve(settings, enclave_of(*o), std::time(nullptr));
  if (!o->resolved_security->warning.empty())
    std::cerr << "[WARN] " << qualified_name(o->ns, "/" + o->name) << ": " << o->resolved_security->warning
              << "\n";
}

dds::DomainParticipantQos participant_qos(const NodeOptions& o, const std::string& name) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(name);
  NodeOptions resolved = o;
  if (!resolved.resolved_security) resolve_security(&resolved);
  const security::Resolution& sec = *resolved.resolved_security;
  // ROS 2 (Humble) reads the security enclave from USER_DATA.
  const std::string enclave = "enclave=" + sec.enclave + ";";
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));
  if (sec.files) {
    // The builtin plugins as rmw_fastrtps configures them from an SROS2 enclave.
    const auto uri = [](const std::string& path) { return "file://" + path; };
    auto& props = qos.properties().properties();
    props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(sec.files->identity_ca));
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(sec.files->certificate));
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(sec.files->private_key));
    props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                       uri(sec.files->permissions_ca));
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(sec.files->governance));
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(sec.files->permissions));
    props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  if (o.transport == "profile") return qos;  // FASTRTPS_DEFAULT_PROFILES_FILE decides
  // A participant that joins while the others are busy (a deployment starting, a respawn) can miss the
  // initial announcement burst and then waits for the next periodic one: 3 s by default, long enough to lose
  // the start of a flight. Announce for longer at start and every second after.
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.initial_announcements.count = 10;
  discovery.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 200'000'000);
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(1, 0);

  auto& transport = qos.transport();
  transport.use_builtin_transports = false;
  transport.user_transports.clear();
  if (o.transport == "default" || o.transport == "shm") {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(o.shm_segment_bytes);
    transport.user_transports.push_back(shm);
  }
  if (o.transport == "default" || o.transport == "udp") {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = o.udp_buffer_bytes;
    udp->receiveBufferSize = o.udp_buffer_bytes;
    if (o.localhost_only) udp->interfaceWhiteList.emplace_back("127.0.0.1");
    transport.user_transports.push_back(udp);
  }
  transport.send_socket_buffer_size = o.udp_buffer_bytes;
  transport.listen_socket_buffer_size = o.udp_buffer_bytes;
  return qos;
}

dds::DomainParticipant* create_domain_participant(const NodeOptions& o, const std::string& name,
                                                  int recreation, dds::DomainParticipantListener* listener,
                                                  const dds::StatusMask& mask) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos = participant_qos(o, name);
  // Every process numbers its participants from 0 and takes the first ports no live process holds; after a
  // kill -9 those are the dead participant's, and the other processes go on writing into the shared-memory
  // port they had opened for it, which nobody reads any more (eProsima/Fast-DDS#5469): a respawned process
  // saw no data, or was seen by nobody. Ids from 30 up (a deployment has fewer participants on a host) give
  // it ports nobody had. The id must be free in this process (the recorder has two participants): Fast DDS
  // fails on a taken one, and deleting that half-made participant crashes in 2.9.
  if (recreation > 0 || std::getenv("MSL_RESPAWN") != nullptr) {
    constexpr int kFreshIdBase = 30, kFreshIds = 30;  // id <= 59 keeps domain 232's ports under 65536
    std::set<int> taken;
    for (const auto* other : factory->lookup_participants(static_cast<dds::DomainId_t>(o.domain_id))) {
      const auto& prefix = other->guid().guidPrefix.value;  // bytes 8-11: the participant id
      taken.insert(prefix[8] | prefix[9] << 8 | prefix[10] << 16 | prefix[11] << 24);
    }
    const int first = static_cast<int>((getpid() + 7 * recreation) % kFreshIds);
    for (int k = 0; k < kFreshIds; ++k) {
      const int id = kFreshIdBase + (first + k) % kFreshIds;
      if (taken.count(id)) continue;
      qos.wire_protocol().participant_id = id;
      break;
    }
  }
  if (auto* participant = factory->create_participant(o.domain_id, qos, listener, mask)) return participant;
  const auto& sec = o.resolved_security;
  throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(o.domain_id) +
                           (sec && sec->files ? " with DDS Security (enclave " + sec->files->dir + ")" : ""));
}

struct Node::DiagnosticsWriter {
  std::shared_ptr<Publisher<diagnostic_msgs::msg::DiagnosticArrayPubSubType>> publisher;
  std::string hardware_id;
};

void declare_node_options(params::ParameterSet& params, NodeOptions* o) {
  if (const char* env = std::getenv("ROS_DOMAIN_ID"); env && *env) o->domain_id = std::atoi(env);
  params.declare("node.name", &o->name, "node name: participant name and /diagnostics status name");
  params.declare("node.namespace", &o->ns, "ROS namespace of every topic, e.g. /robot1");
  params.declare("node.domain_id", &o->domain_id, "DDS domain id (default: ROS_DOMAIN_ID, else 0)")
      .range(0, 232);
  params.declare("node.transport", &o->transport, "DDS transports: default = shared memory + UDPv4")
      .choices({"default", "udp", "shm", "profile"});
  params.declare("node.localhost_only", &o->localhost_only, "UDP on the loopback interface only");
  params.declare("node.shm_segment_bytes", &o->shm_segment_bytes, "shared-memory segment size [bytes]")
      .range(1 << 16, 1 << 30);
  params.declare("node.udp_buffer_bytes", &o->udp_buffer_bytes, "UDP socket buffer size [bytes]")
      .range(1 << 16, 1 << 28);
  params.declare("node.diagnostics_period_s", &o->diagnostics_period_s, "/diagnostics heartbeat period [s]")
      .range(0.05, 60.0);
  params.declare("node.enclave", &o->enclave,
                 "DDS Security enclave in ROS_SECURITY_KEYSTORE (empty: /<namespace>/<node name>)");
  params
      .declare("node.handshake_timeout_s", &o->handshake_timeout_s,
               "DDS Security: a peer neither authenticated nor refused this long after its discovery (a lost "
               "handshake) makes the node re-create its participant; 0 = never [s]")
      .range(0.0, 3600.0);
  params
      .declare("node.stream_timeout_s", &o->stream_timeout_s,
               "a subscription that was receiving, went silent and got a new writer that sends nothing this "
               "long makes the node re-create its participant (Fast DDS shared memory stuck after a writer "
               "was killed); 0 = never [s]")
      .range(0.0, 3600.0);
}

std::optional<int> load_parameters(int argc, char** argv, params::ParameterSet& params, NodeOptions* options,
                                   const std::function<void()>& finish) {
  if (options->name.empty()) options->name = params.component();
  declare_node_options(params, options);
  std::vector<std::string> overrides;
  std::string config;
  bool check_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << "usage: " << argv[0] << " [--config FILE] [--set key=value]... [--check-params]\n\n"
                << params.help();
      return 0;
    } else if (arg == "--check-params") {
      check_only = true;
    } else if ((arg == "--config" || arg == "--set") && i + 1 < argc) {
      (arg == "--config" ? config = argv[++i] : overrides.emplace_back(argv[++i]));
    } else if (arg.rfind("--config=", 0) == 0) {
      config = arg.substr(9);
    } else if (arg.rfind("--set=", 0) == 0) {
      overrides.push_back(arg.substr(6));
    } else {
      std::cerr << params.component() << ": unknown argument '" << arg << "' (see --help)\n";
      return kConfigurationErrorExit;
    }
  }
  try {
    if (!config.empty()) params.load_file(config);
    for (const auto& o : overrides) params.apply_override(o);
    params.check_required();
    if (finish) finish();
    resolve_security(options);
  } catch (const params::ParameterError& e) {
    std::cerr << "configuration error: " << e.what() << "\n";
    return kConfigurationErrorExit;
  } catch (const std::exception& e) {
    std::cerr << "configuration error: " << params.component() << ": " << e.what() << "\n";
    return kConfigurationErrorExit;
  }
  if (check_only) {
    std::cout << params.component() << ": parameters ok\n";
    return 0;
  }
  return std::nullopt;
}

void Diagnostics::set_status(Level level, std::string message) {
  level_ = level;
  message_ = std::move(message);
}
void Diagnostics::set(const std::string& key, std::string value) { values_[key] = std::move(value); }
void Diagnostics::increment(const std::string& key, std::uint64_t n) {
  values_[key] = std::to_string(counters_[key] += n);
}
std::uint64_t Diagnostics::counter(const std::string& key) const {
  auto it = counters_.find(key);
  return it == counters_.end() ? 0 : it->second;
}

// The participant's listener: only the peer watch (readers are served through the WaitSet).
struct Node::ParticipantListener : dds::DomainParticipantListener {
  void on_participant_discovery(dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    watch.on_discovery(info);
  }
#if HAVE_SECURITY
  void onParticipantAuthentication(dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    watch.on_authentication(info);
  }
#endif
  runtime::PeerWatch watch;
};

Node::Node(NodeOptions options)
    : options_(std::move(options)),
      log_(qualified_name(options_.ns, options_.name)),
      peers_(std::make_unique<ParticipantListener>()),
      respawned_(std::getenv("MSL_RESPAWN") != nullptr) {
  if (!options_.resolved_security) resolve_security(&options_);
  create_participant();
  waitset_.attach_condition(wake_);

  diagnostics_writer_ = std::make_unique<DiagnosticsWriter>();
  diagnostics_writer_->publisher =
      create_publisher<diagnostic_msgs::msg::DiagnosticArrayPubSubType>(topics::kDiagnostics);
  char host[256] = {};
  gethostname(host, sizeof(host) - 1);
  diagnostics_writer_->hardware_id = host;
  create_timer(options_.diagnostics_period_s, [this] { publish_diagnostics(); });
}

Node::~Node() {
  waitset_.detach_condition(wake_);
  diagnostics_writer_.reset();
  delete_participant();
}

void Node::create_participant() {
  // No status in the mask: readers are served through the WaitSet, never through this listener.
  participant_ = create_domain_participant(options_, qualified_name(options_.ns, options_.name), recreations_,
                                           peers_.get(), dds::StatusMask::none());
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create DDS publisher/subscriber");
  // rmw's graph topic: raw DDS name, reliable, transient local, keep last 1 (late joiners get the latest).
  auto* topic = find_or_create_topic(
      kGraphTopic, std::make_unique<ReceivedType<rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType>>());
  dds::DataWriterQos q = publisher_->get_default_datawriter_qos();
  apply(kGraphQos, q);
  graph_writer_ = publisher_->create_datawriter(topic, q);
  if (!graph_writer_) throw std::runtime_error("cannot create the ros_discovery_info writer");
  // Read as every ROS 2 participant reads it, though nothing here uses the graph: its acknowledgements tell
  // a writer (the player) that this participant has processed its announcements. Keep last 1, never taken.
  dds::DataReaderQos rq = subscriber_->get_default_datareader_qos();
  apply(kGraphQos, rq);
  if (!subscriber_->create_datareader(topic, rq))
    throw std::runtime_error("cannot create the ros_discovery_info reader");
}

void Node::delete_participant() {
  // Entities go before the participant; readers are detached from the WaitSet first.
  for (auto& s : subscriptions_) {
    if (!s->reader) continue;
    waitset_.detach_condition(s->reader->get_statuscondition());
    subscriber_->delete_datareader(s->reader);
    s->reader = nullptr;
  }
  for (auto& w : writers_) *w.slot = nullptr;
  graph_writer_ = nullptr;
  reader_guids_.clear();
  writer_guids_.clear();
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

void Node::recover_stuck_participant() {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_recovery_check_) return;
  next_recovery_check_ = now + std::chrono::seconds(1);
  constexpr int kMaxRecreations = runtime::PeerWatch::kMaxRecreations;
  if (recreations_ >= kMaxRecreations) return;
  std::string why = stuck_stream(now);
  if (why.empty()) why = stuck_handshake(now);
  if (why.empty()) return;
  ++recreations_;
  log_.warn(why + ": re-creating this node's participant (" + std::to_string(recreations_) + " of at most " +
            std::to_string(kMaxRecreations) + ")");
  diagnostics_.increment("dds_participant_recreations");
  recreate_participant();
}

std::string Node::stuck_handshake(std::chrono::steady_clock::time_point now) const {
  const auto& sec = options_.resolved_security;
  if (!sec || !sec->files || options_.handshake_timeout_s <= 0) return "";
  const auto peer = peers_->watch.stuck(now, options_.handshake_timeout_s);
  if (!peer) return "";
  std::ostringstream message;
  message << "participant " << *peer << " discovered " << options_.handshake_timeout_s
          << " s ago is neither authenticated nor refused (a lost DDS Security handshake)";
  return message.str();
}

std::string Node::stuck_stream(std::chrono::steady_clock::time_point now) const {
  if (options_.stream_timeout_s <= 0) return "";
  const auto timeout = std::chrono::duration<double>(options_.stream_timeout_s);
  for (const auto& s : subscriptions_) {
    // Armed only for a stream that was flowing (a writer that matched before its first sample is no sign),
    // or, in a respawned process, for every stream: the system it joins is running.
    if (!(s->last_sample || respawned_) || !s->writer_matched_at ||
        (s->last_sample && *s->last_sample >= *s->writer_matched_at) || s->writers_now == 0 ||
        now - *s->writer_matched_at < timeout)
      continue;
    std::ostringstream message;
    message << topic_name(s->ros_name) << ": a " << (s->last_sample ? "new " : "") << "writer matched "
            << options_.stream_timeout_s << " s ago and sent nothing"
            << (s->last_sample ? ", and the stream stopped before it" : " to this respawned process")
            << " (Fast DDS shared memory stuck after a process was killed?)";
    return message.str();
  }
  return "";
}

void Node::recreate_participant() {
  delete_participant();
  peers_->watch.clear();
  create_participant();
  for (auto& w : writers_) *w.slot = create_writer(w);
  for (auto& s : subscriptions_) {
    s->reader = create_reader(*s);
    s->writers_matched = s->writers_now = 0;  // the new reader counts its own matches
    s->writer_matched_at.reset();
    auto& condition = s->reader->get_statuscondition();
    condition.set_enabled_statuses(dds::StatusMask::data_available());
    waitset_.attach_condition(condition);
  }
  publish_graph();
}

TimeNs Node::to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<TimeNs>(t.seconds()) * kNsPerSecond + static_cast<TimeNs>(t.nanosec());
}

TimeNs Node::now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

dds::Topic* Node::find_or_create_topic(const std::string& name, std::unique_ptr<dds::TopicDataType> type) {
  const std::string type_name = type->getName();
  if (!participant_->find_type(type_name).get()) {
    dds::TypeSupport support(type.release());
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register DDS type " + type_name);
  }
  if (auto* existing = participant_->lookup_topicdescription(name)) {
    if (existing->get_type_name() != type_name)
      throw std::runtime_error("topic " + name + " already has type " + existing->get_type_name());
    return dynamic_cast<dds::Topic*>(existing);
  }
  auto* topic = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!topic) throw std::runtime_error("cannot create DDS topic " + name);
  return topic;
}

std::shared_ptr<dds::DataWriter*> Node::make_writer(const std::string& ros_name, const Qos& qos,
                                                    TypeFactory type) {
  WriterSpec spec{ros_name, qos, std::move(type), std::make_shared<dds::DataWriter*>(nullptr)};
  *spec.slot = create_writer(spec);
  writers_.push_back(spec);
  publish_graph();
  return spec.slot;
}

std::string Node::refusal(const char* action) const {
  const auto& sec = options_.resolved_security;
  if (!sec || !sec->files) return "";
  // Access control refuses an endpoint the grant does not name; that is the likely reason with security on.
  return std::string(": the enclave's permissions (") + sec->files->dir +
         "/permissions.xml) may not allow to " + action + " it";
}

dds::DataWriter* Node::create_writer(const WriterSpec& spec) {
  auto* topic = find_or_create_topic(topic_name(spec.ros_name), spec.type());
  dds::DataWriterQos wqos = publisher_->get_default_datawriter_qos();
  apply(spec.qos, wqos);
  auto* writer = publisher_->create_datawriter(topic, wqos);
  if (!writer)
    throw std::runtime_error("cannot create a DDS writer on " + topic->get_name() + refusal("publish"));
  writer_guids_.push_back(writer->guid());
  return writer;
}

dds::DataReader* Node::create_reader(const Subscription& sub) {
  auto* topic = find_or_create_topic(topic_name(sub.ros_name), sub.type());
  dds::DataReaderQos rqos = subscriber_->get_default_datareader_qos();
  apply(sub.qos, rqos);
  auto* reader = subscriber_->create_datareader(topic, rqos);
  if (!reader)
    throw std::runtime_error("cannot create a DDS reader on " + topic->get_name() + refusal("subscribe"));
  reader_guids_.push_back(reader->guid());
  return reader;
}

namespace {
// rmw_fastrtps' GID of a GUID: prefix (12 bytes), entity id (4 bytes), zeros up to Humble's 24 bytes.
rmw_dds_common::msg::Gid gid_of(const eprosima::fastrtps::rtps::GUID_t& guid) {
  rmw_dds_common::msg::Gid gid;
  std::array<std::uint8_t, 24> data{};
  std::memcpy(data.data(), guid.guidPrefix.value, 12);
  std::memcpy(data.data() + 12, guid.entityId.value, 4);
  gid.data(data);
  return gid;
}
}  // namespace

std::string graph_type_name() { return rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType().getName(); }

std::vector<std::uint8_t> graph_sample_without_nodes(const eprosima::fastrtps::rtps::GUID_t& participant) {
  rmw_dds_common::msg::ParticipantEntitiesInfo info;
  info.gid(gid_of(participant));
  rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&info)());
  if (!type.serialize(&info, &payload))
    throw std::runtime_error("cannot serialize a ros_discovery_info sample");
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

void Node::publish_graph() {
  if (!graph_writer_) return;
  rmw_dds_common::msg::ParticipantEntitiesInfo info;
  info.gid(gid_of(participant_->guid()));
  rmw_dds_common::msg::NodeEntitiesInfo node;
  std::string ns = qualified_name(options_.ns, "/");  // "/" or "/robot7/"
  if (ns.size() > 1) ns.pop_back();
  node.node_namespace(ns);
  node.node_name(options_.name);
  for (const auto& g : reader_guids_) node.reader_gid_seq().push_back(gid_of(g));
  for (const auto& g : writer_guids_) node.writer_gid_seq().push_back(gid_of(g));
  info.node_entities_info_seq().push_back(node);
  graph_writer_->write(&info);
}

void Node::add_subscription(std::unique_ptr<Subscription> sub) {
  sub->reader = create_reader(*sub);
  publish_graph();
  auto& condition = sub->reader->get_statuscondition();
  condition.set_enabled_statuses(dds::StatusMask::data_available());
  waitset_.attach_condition(condition);
  subscriptions_.push_back(std::move(sub));
}

void Node::create_timer(double period_s, std::function<void()> callback) {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(period_s));
  timers_.push_back(Timer{period, std::chrono::steady_clock::now() + period, std::move(callback)});
}

void Node::request_shutdown() {
  shutdown_ = true;
  wake_.set_trigger_value(true);
}

std::size_t Node::drain_subscriptions() {
  // Every reader, not only the triggered ones: cheap, and no sample waits for the next wake-up.
  const auto now = std::chrono::steady_clock::now();
  std::size_t taken = 0;
  for (auto& s : subscriptions_) {
    dds::SubscriptionMatchedStatus status;
    if (s->reader->get_subscription_matched_status(status) == ReturnCode_t::RETCODE_OK) {
      if (status.total_count > s->writers_matched) s->writer_matched_at = now;
      s->writers_matched = status.total_count;
      s->writers_now = status.current_count;
    }
    const std::size_t n = s->drain();
    if (n > 0) s->last_sample = now;
    taken += n;
  }
  return taken;
}

bool Node::spin_once(std::chrono::nanoseconds timeout) {
  if (!ok()) return false;
  auto now = std::chrono::steady_clock::now();
  auto deadline = now + timeout;
  for (const auto& t : timers_) deadline = std::min(deadline, t.next);
  const auto wait = std::max(std::chrono::nanoseconds(0),
                             std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now));
  dds::ConditionSeq active;
  waitset_.wait(active, eprosima::fastrtps::Duration_t(static_cast<int32_t>(wait.count() / 1000000000),
                                                       static_cast<uint32_t>(wait.count() % 1000000000)));
  const std::size_t taken = drain_subscriptions();
  if (taken > 0 && drained_) {
    // A sample that reached a reader after its turn (the node descheduled while it took another reader's
    // backlog) would be fused only at the next wake-up, behind the other stream: take every reader again
    // until a round finds them all empty.
    constexpr int kMaxRounds = 16;
    for (int round = 0; round < kMaxRounds && ok() && drain_subscriptions() > 0; ++round) {
    }
    drained_();
  }
  recover_stuck_participant();
  now = std::chrono::steady_clock::now();
  for (auto& t : timers_) {
    if (now >= t.next) {
      t.next += t.period;
      if (t.next < now) t.next = now + t.period;  // skip missed ticks instead of bursting
      t.callback();
    }
  }
  return ok();
}

void Node::spin() {
  if (diagnostics_.message_ == "starting") diagnostics_.set_status(Level::kOk, "running");
  publish_diagnostics();
  while (spin_once(std::chrono::milliseconds(100))) {
  }
  diagnostics_.set_status(Level::kStale, "shutting down");
  publish_diagnostics();
}

void Node::publish_diagnostics() {
  peers_->watch.report(diagnostics_);
  diagnostic_msgs::msg::DiagnosticArray array;
  array.header().stamp(to_ros_time(now()));
  diagnostic_msgs::msg::DiagnosticStatus status;
  status.level(static_cast<std::uint8_t>(diagnostics_.level_));
  status.name(qualified_name(options_.ns, options_.name));
  status.message(diagnostics_.message_);
  status.hardware_id(diagnostics_writer_->hardware_id);
  for (const auto& [key, value] : diagnostics_.values_) {
    diagnostic_msgs::msg::KeyValue kv;
    kv.key(key);
    kv.value(value);
    status.values().push_back(kv);
  }
  array.status().push_back(status);
  diagnostics_writer_->publisher->publish(array);
}

}  // namespace msl::runtime
