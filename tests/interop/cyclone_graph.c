/* A foreign reader of the ROS 2 graph (CycloneDDS, C), standing in for `ros2 node info`: reads
 * ros_discovery_info (rmw_dds_common/ParticipantEntitiesInfo, Humble's 24-byte GIDs) and the DDS builtin
 * publication and subscription topics, and prints a node's readers and writers once every GID the node
 * announces is an endpoint this peer discovered, of the announcing participant.
 *
 * usage: msl_cyclone_graph DOMAIN NODE_NAME [--namespace NS] [--timeout S] [--min-endpoints N]
 * Exit 0 when the node was found with at least N (default 1) endpoints, all matched; 1 otherwise. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"

#define MAX_ENDPOINTS 4096

typedef struct {
  dds_guid_t key, participant;
  char topic[256];
  int is_writer;
} Endpoint;

static Endpoint endpoints[MAX_ENDPOINTS];
static int endpoint_count = 0;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void take_endpoints(dds_entity_t reader, int is_writer) {
  void* samples[16] = {0};
  dds_sample_info_t info[16];
  for (;;) {
    const int n = dds_take(reader, samples, info, 16, 16);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data || endpoint_count >= MAX_ENDPOINTS) continue;
      const dds_builtintopic_endpoint_t* e = samples[i];
      Endpoint* out = &endpoints[endpoint_count++];
      out->key = e->key;
      out->participant = e->participant_key;
      snprintf(out->topic, sizeof out->topic, "%s", e->topic_name);
      out->is_writer = is_writer;
    }
    dds_return_loan(reader, samples, n);
  }
}

/* The discovered endpoint with this GID (its first 16 bytes: GUID prefix + entity id), or NULL. */
static const Endpoint* find_endpoint(const uint8_t* gid, int is_writer) {
  for (int i = 0; i < endpoint_count; ++i)
    if (endpoints[i].is_writer == is_writer && memcmp(endpoints[i].key.v, gid, 16) == 0) return &endpoints[i];
  return NULL;
}

static int zero_padding(const uint8_t* gid) {
  for (int i = 16; i < 24; ++i)
    if (gid[i]) return 0;
  return 1;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s DOMAIN NODE_NAME [--namespace NS] [--timeout S] [--min-endpoints N]\n",
            argv[0]);
    return 2;
  }
  const int domain = atoi(argv[1]);
  const char* name = argv[2];
  const char* ns = "/";
  double timeout_s = 20;
  long min_endpoints = 1;
  for (int i = 3; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--namespace"))
      ns = argv[i + 1];
    else if (!strcmp(argv[i], "--timeout"))
      timeout_s = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--min-endpoints"))
      min_endpoints = atol(argv[i + 1]);
    else {
      fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_graph: cannot create a participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  dds_entity_t pubs = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL);
  dds_entity_t subs = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL);
  dds_entity_t topic = dds_create_topic(participant, &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc,
                                        "ros_discovery_info", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t graph = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (pubs < 0 || subs < 0 || topic < 0 || graph < 0) {
    fprintf(stderr, "cyclone_graph: cannot create the readers\n");
    return 1;
  }

  enum { kMaxSamples = 1024 };
  static void* samples[kMaxSamples];
  static dds_sample_info_t info[kMaxSamples];
  int ok = 0;
  char problem[256] = "never announced";
  const double start = now_s();
  while (!ok && now_s() - start < timeout_s) {
    take_endpoints(pubs, 1);
    take_endpoints(subs, 0);
    memset(samples, 0, sizeof samples);
    const int n = dds_read(graph, samples, info, kMaxSamples, kMaxSamples);
    /* The newest announcement of the node decides (a node republishes at every new endpoint). */
    for (int i = n - 1; i >= 0 && !ok; --i) {
      if (!info[i].valid_data) continue;
      const rmw_dds_common_msg_dds__ParticipantEntitiesInfo_* p = samples[i];
      const rmw_dds_common_msg_dds__NodeEntitiesInfo_* node = NULL;
      for (uint32_t k = 0; k < p->node_entities_info_seq._length; ++k) {
        const rmw_dds_common_msg_dds__NodeEntitiesInfo_* c = &p->node_entities_info_seq._buffer[k];
        if (!strcmp(c->node_name, name) && !strcmp(c->node_namespace, ns)) node = c;
      }
      if (!node) continue;
      const long total = (long)node->reader_gid_seq._length + (long)node->writer_gid_seq._length;
      int matched = total >= min_endpoints && zero_padding(p->gid.data);
      for (int w = 0; w < 2 && matched; ++w) {
        const dds_sequence_rmw_dds_common_msg_dds__Gid_* seq =
            w ? &node->writer_gid_seq : &node->reader_gid_seq;
        for (uint32_t k = 0; k < seq->_length && matched; ++k) {
          const Endpoint* e = find_endpoint(seq->_buffer[k].data, w);
          matched = e && zero_padding(seq->_buffer[k].data) && memcmp(e->participant.v, p->gid.data, 16) == 0;
        }
      }
      if (!matched) { /* not all discovered yet: try again */
        snprintf(problem, sizeof problem,
                 "announced with %ld endpoints, not all of them discovered (%d known)", total,
                 endpoint_count);
        break;
      }
      printf("cyclone_graph: node %s%s%s: %u readers, %u writers\n", ns, strcmp(ns, "/") ? "/" : "", name,
             node->reader_gid_seq._length, node->writer_gid_seq._length);
      for (int w = 0; w < 2; ++w) {
        const dds_sequence_rmw_dds_common_msg_dds__Gid_* seq =
            w ? &node->writer_gid_seq : &node->reader_gid_seq;
        for (uint32_t k = 0; k < seq->_length; ++k)
          printf("cyclone_graph:   %s %s\n", w ? "writer" : "reader",
                 find_endpoint(seq->_buffer[k].data, w)->topic);
      }
      ok = 1;
    }
    if (n > 0) dds_return_loan(graph, samples, n);
    if (!ok) dds_sleepfor(DDS_MSECS(50));
  }
  if (!ok) fprintf(stderr, "cyclone_graph: node %s in %s: %s after %.0f s\n", name, ns, problem, timeout_s);
  dds_delete(participant);
  return ok ? 0 : 1;
}
