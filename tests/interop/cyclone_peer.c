/* A foreign DDS peer (CycloneDDS, C) standing in for ROS 2 tools: subscribes to our topics by their ROS 2 DDS
 * names and types, checks field values, and publishes robot sensor topics into our nav_fuser.
 *
 * usage: msl_cyclone_peer DOMAIN [--images N] [--tracks N] [--odom N] [--publish-robot SECONDS] [--timeout S]
 *                         [--namespace NS] [--play-dataset DIR]
 * --play-dataset plays a DATASET.md folder's joints0 + imu0 as a robot's hardware driver would, on the
 * camera's clock: at the first image on <NS>/camera/image_raw (stamp s0) every sample is published with stamp
 * s0 + (t - first cam0 stamp), at that wall time (a little ahead); samples before the first image at once.
 * Exit 0 when every requested count was reached with every checked field as expected. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "msl_msgs/msg/BallTrackArray.h"
#include "nav_msgs/msg/Odometry.h"
#include "sensor_msgs/msg/Image.h"
#include "sensor_msgs/msg/Imu.h"
#include "sensor_msgs/msg/JointState.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static builtin_interfaces_msg_dds__Time_ stamp_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  builtin_interfaces_msg_dds__Time_ t = {(int32_t)ts.tv_sec, (uint32_t)ts.tv_nsec};
  return t;
}

typedef struct {
  long wanted, received, bad;
  char first_error[256];
} Counter;

static void bad(Counter* c, const char* what) {
  if (c->bad++ == 0) snprintf(c->first_error, sizeof c->first_error, "%s", what);
}

static void check_image(const sensor_msgs_msg_dds__Image_* m, Counter* c) {
  c->received++;
  if (m->height != 480 || m->width != 640) return bad(c, "image size is not 640x480");
  if (strcmp(m->encoding, "bgr8") != 0) return bad(c, "encoding is not bgr8");
  if (m->step != 1920) return bad(c, "step is not 1920");
  if (m->data._length != 921600) return bad(c, "data is not 921600 bytes");
  /* msl_probe_pub fills byte i with i*31 (byte 0 carries the frame number). */
  for (uint32_t i = 1; i < 4096; ++i)
    if (m->data._buffer[i] != (uint8_t)(i * 31u)) return bad(c, "image bytes differ from the pattern");
  if (m->header.stamp.sec <= 0) return bad(c, "image stamp not set");
}

/* One row of joints0/data.csv (stamp, left, right, kicker) or imu0/data.csv (stamp, gyro xyz, accel xyz). */
typedef struct {
  long long t;
  double v[6];
} Row;

typedef struct {
  Row* rows;
  size_t n, next;
} Rows;

static int load_rows(const char* path, int columns, Rows* out) {
  FILE* f = fopen(path, "r");
  if (!f) return 0;
  char line[512];
  size_t cap = 0;
  out->rows = NULL;
  out->n = out->next = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#' || line[0] == '\n') continue;
    Row r;
    memset(&r, 0, sizeof r);
    const int got = sscanf(line, "%lld,%lf,%lf,%lf,%lf,%lf,%lf", &r.t, &r.v[0], &r.v[1], &r.v[2], &r.v[3],
                           &r.v[4], &r.v[5]);
    if (got != columns + 1) {
      fclose(f);
      fprintf(stderr, "cyclone_peer: %s: bad line '%s'\n", path, line);
      return 0;
    }
    if (out->n == cap) {
      cap = cap ? 2 * cap : 1024;
      out->rows = realloc(out->rows, cap * sizeof(Row));
    }
    out->rows[out->n++] = r;
  }
  fclose(f);
  return out->n > 0;
}

static long long first_stamp(const char* path) {
  FILE* f = fopen(path, "r");
  if (!f) return -1;
  char line[512];
  long long t = -1;
  while (t < 0 && fgets(line, sizeof line, f))
    if (line[0] != '#') sscanf(line, "%lld", &t);
  fclose(f);
  return t;
}

static builtin_interfaces_msg_dds__Time_ stamp_of(long long ns) {
  builtin_interfaces_msg_dds__Time_ t = {(int32_t)(ns / 1000000000LL), (uint32_t)(ns % 1000000000LL)};
  return t;
}

static int finite3(double a, double b, double d) { return isfinite(a) && isfinite(b) && isfinite(d); }

static void check_tracks(const msl_msgs_msg_dds__BallTrackArray_* m, Counter* c) {
  if (m->tracks._length == 0) return; /* frames without tracks are fine; count those with */
  c->received++;
  if (strcmp(m->header.frame_id, "world") != 0) return bad(c, "tracks frame_id is not world");
  for (uint32_t i = 0; i < m->tracks._length; ++i) {
    const msl_msgs_msg_dds__BallTrack_* t = &m->tracks._buffer[i];
    if (t->id == 0) return bad(c, "track id 0");
    if (t->phase > 3 || t->motion > 1) return bad(c, "track phase or motion out of range");
    if (!finite3(t->position.x, t->position.y, t->position.z)) return bad(c, "track position not finite");
    if (!(t->confidence >= 0.0 && t->confidence <= 1.0)) return bad(c, "confidence outside [0, 1]");
    if (fabs(t->position.x) > 20 || fabs(t->position.y) > 15 || t->position.z < -1 || t->position.z > 10)
      return bad(c, "track position outside the field");
    if (t->has_impact && fabs(t->impact_point.z - 0.11) > 0.05)
      return bad(c, "impact not at ball-radius height");
  }
}

static void check_odom(const nav_msgs_msg_dds__Odometry_* m, Counter* c) {
  c->received++;
  if (strcmp(m->header.frame_id, "world") != 0) return bad(c, "odom frame_id is not world");
  if (strcmp(m->child_frame_id, "base_link") != 0) return bad(c, "odom child_frame_id is not base_link");
  const geometry_msgs_msg_dds__Quaternion_* q = &m->pose.pose.orientation;
  if (fabs(q->x * q->x + q->y * q->y + q->z * q->z + q->w * q->w - 1.0) > 1e-6)
    return bad(c, "odom orientation is not a unit quaternion");
  for (int i = 0; i < 36; ++i)
    if (!isfinite(m->pose.covariance[i]) || !isfinite(m->twist.covariance[i]))
      return bad(c, "covariance not finite");
  if (!(m->pose.covariance[0] > 0)) return bad(c, "odom x variance not positive");
}

static dds_entity_t reader(dds_entity_t participant, const dds_topic_descriptor_t* desc, const char* name,
                           int reliable) {
  dds_entity_t topic = dds_create_topic(participant, desc, name, NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  if (reliable)
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  else
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  dds_entity_t r = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  return r;
}

static dds_entity_t writer(dds_entity_t participant, const dds_topic_descriptor_t* desc, const char* name) {
  dds_entity_t topic = dds_create_topic(participant, desc, name, NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 50);
  dds_entity_t w = dds_create_writer(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  return w;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr,
            "usage: %s DOMAIN [--images N] [--tracks N] [--odom N] [--publish-robot S] [--timeout S]\n",
            argv[0]);
    return 2;
  }
  const int domain = atoi(argv[1]);
  Counter images = {0}, tracks = {0}, odom = {0};
  double publish_s = 0, timeout_s = 30;
  const char* ns = "";
  const char* play = NULL;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--images"))
      images.wanted = atol(argv[i + 1]);
    else if (!strcmp(argv[i], "--tracks"))
      tracks.wanted = atol(argv[i + 1]);
    else if (!strcmp(argv[i], "--odom"))
      odom.wanted = atol(argv[i + 1]);
    else if (!strcmp(argv[i], "--publish-robot"))
      publish_s = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--timeout"))
      timeout_s = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--namespace"))
      ns = argv[i + 1];
    else if (!strcmp(argv[i], "--play-dataset"))
      play = argv[i + 1];
    else {
      fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 2;
    }
  }

  Rows joints = {0}, imu = {0};
  long long cam0 = -1;
  if (play) {
    char path[1024];
    snprintf(path, sizeof path, "%s/joints0/data.csv", play);
    const int ok_joints = load_rows(path, 3, &joints);
    snprintf(path, sizeof path, "%s/imu0/data.csv", play);
    const int ok_imu = load_rows(path, 6, &imu);
    snprintf(path, sizeof path, "%s/cam0/data.csv", play);
    cam0 = first_stamp(path);
    if (!ok_joints || !ok_imu || cam0 < 0) {
      fprintf(stderr, "cyclone_peer: cannot play %s (joints0, imu0 and cam0 data.csv)\n", play);
      return 2;
    }
  }
  /* ROS 2 topic names under the namespace: rt/<ns>/<name>. */
  char topic[6][256];
  const char* suffix[6] = {"camera/image_raw", "ball/tracks", "odom", "robot/joint_states", "robot/imu", ""};
  for (int k = 0; k < 5; ++k) snprintf(topic[k], sizeof topic[k], "rt%s/%s", ns, suffix[k]);

  dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_peer: cannot create a participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  dds_entity_t image_reader =
      images.wanted || play ? reader(participant, &sensor_msgs_msg_dds__Image__desc, topic[0], 0) : 0;
  dds_entity_t tracks_reader =
      tracks.wanted ? reader(participant, &msl_msgs_msg_dds__BallTrackArray__desc, topic[1], 1) : 0;
  dds_entity_t odom_reader =
      odom.wanted ? reader(participant, &nav_msgs_msg_dds__Odometry__desc, topic[2], 1) : 0;
  dds_entity_t joints_writer =
      publish_s > 0 || play ? writer(participant, &sensor_msgs_msg_dds__JointState__desc, topic[3]) : 0;
  dds_entity_t imu_writer =
      publish_s > 0 || play ? writer(participant, &sensor_msgs_msg_dds__Imu__desc, topic[4]) : 0;
  long long image0 = -1; /* stamp of the first image [ns], the clock the dataset is played on */
  double image0_wall = 0;
  long images_seen = 0;

  void* samples[1] = {NULL};
  dds_sample_info_t info[1];
  const double start = now_s();
  double next_imu = start, next_joint = start;
  long imu_sent = 0, joints_sent = 0;
  int ok_play = 1;
  char* names[3] = {"left_wheel", "right_wheel", "kicker"};
  while (now_s() - start < timeout_s) {
    const double t = now_s();
    /* Robot driving straight at 0.5 m/s: wheels of radius 0.05 m turn at 10 rad/s, gyro reads 0. */
    if (publish_s > 0 && t - start < publish_s) {
      if (t >= next_imu) {
        sensor_msgs_msg_dds__Imu_ imu;
        memset(&imu, 0, sizeof imu);
        imu.header.stamp = stamp_now();
        imu.header.frame_id = "imu";
        imu.orientation.w = 1.0;
        imu.orientation_covariance[0] = -1.0; /* ROS: orientation not provided */
        imu.linear_acceleration.z = 9.81;
        dds_write(imu_writer, &imu);
        imu_sent++;
        next_imu += 1.0 / 200.0;
      }
      if (t >= next_joint) {
        const double angle = 10.0 * (t - start);
        double position[3] = {angle, angle, 0.0};
        sensor_msgs_msg_dds__JointState_ js;
        memset(&js, 0, sizeof js);
        js.header.stamp = stamp_now();
        js.header.frame_id = "base_link";
        js.name._length = js.name._maximum = 3;
        js.name._buffer = names;
        js.position._length = js.position._maximum = 3;
        js.position._buffer = position;
        dds_write(joints_writer, &js);
        joints_sent++;
        next_joint += 1.0 / 100.0;
      }
    }
    if (play && image0 >= 0) {
      /* Publish every sample due by now (plus 20 ms: a driver delivers with little delay). */
      const double ahead = t - image0_wall + 0.02;
      for (;;) {
        const int joint_next = joints.next < joints.n &&
                               (imu.next >= imu.n || joints.rows[joints.next].t <= imu.rows[imu.next].t);
        if (!joint_next && imu.next >= imu.n) break;
        const Row* r = joint_next ? &joints.rows[joints.next] : &imu.rows[imu.next];
        if (1e-9 * (double)(r->t - cam0) > ahead) break;
        const long long stamp = image0 + (r->t - cam0);
        if (joint_next) {
          double position[3] = {r->v[0], r->v[1], r->v[2]};
          sensor_msgs_msg_dds__JointState_ js;
          memset(&js, 0, sizeof js);
          js.header.stamp = stamp_of(stamp);
          js.header.frame_id = "base_link";
          js.name._length = js.name._maximum = 3;
          js.name._buffer = names;
          js.position._length = js.position._maximum = 3;
          js.position._buffer = position;
          dds_write(joints_writer, &js);
          joints_sent++;
          joints.next++;
        } else {
          sensor_msgs_msg_dds__Imu_ m;
          memset(&m, 0, sizeof m);
          m.header.stamp = stamp_of(stamp);
          m.header.frame_id = "imu";
          m.orientation.w = 1.0;
          m.orientation_covariance[0] = -1.0;
          m.angular_velocity.x = r->v[0];
          m.angular_velocity.y = r->v[1];
          m.angular_velocity.z = r->v[2];
          m.linear_acceleration.x = r->v[3];
          m.linear_acceleration.y = r->v[4];
          m.linear_acceleration.z = r->v[5];
          dds_write(imu_writer, &m);
          imu_sent++;
          imu.next++;
        }
      }
    }
    if (image_reader > 0 && dds_take(image_reader, samples, info, 1, 1) > 0) {
      if (info[0].valid_data && play) {
        const sensor_msgs_msg_dds__Image_* m = samples[0];
        images_seen++;
        if (image0 < 0) {
          image0 = (long long)m->header.stamp.sec * 1000000000LL + m->header.stamp.nanosec;
          image0_wall = now_s();
          printf("cyclone_peer: first image stamp %lld ns; playing %s on it\n", image0, play);
          fflush(stdout);
        }
      } else if (info[0].valid_data) {
        check_image(samples[0], &images);
      }
      dds_return_loan(image_reader, samples, 1);
      samples[0] = NULL;
    }
    if (tracks_reader > 0 && dds_take(tracks_reader, samples, info, 1, 1) > 0) {
      if (info[0].valid_data) check_tracks(samples[0], &tracks);
      dds_return_loan(tracks_reader, samples, 1);
      samples[0] = NULL;
    }
    if (odom_reader > 0 && dds_take(odom_reader, samples, info, 1, 1) > 0) {
      if (info[0].valid_data) check_odom(samples[0], &odom);
      dds_return_loan(odom_reader, samples, 1);
      samples[0] = NULL;
    }
    const int played = !play || (image0 >= 0 && joints.next >= joints.n && imu.next >= imu.n);
    const int done = images.received >= images.wanted && tracks.received >= tracks.wanted &&
                     odom.received >= odom.wanted && (publish_s <= 0 || t - start >= publish_s) && played;
    if (done) break;
    dds_sleepfor(DDS_USECS(500));
  }
  printf(
      "cyclone_peer: images %ld/%ld (bad %ld), tracks %ld/%ld (bad %ld), odom %ld/%ld (bad %ld), "
      "published imu %ld, joint_states %ld\n",
      images.received, images.wanted, images.bad, tracks.received, tracks.wanted, tracks.bad, odom.received,
      odom.wanted, odom.bad, imu_sent, joints_sent);
  if (play) {
    printf("cyclone_peer: played %zu/%zu joint states and %zu/%zu imu samples of %s on %ld images\n",
           joints.next, joints.n, imu.next, imu.n, play, images_seen);
    if (joints.next < joints.n || imu.next < imu.n) ok_play = 0;
    free(joints.rows);
    free(imu.rows);
  }
  Counter* all[3] = {&images, &tracks, &odom};
  int ok = ok_play;
  for (int i = 0; i < 3; ++i) {
    if (all[i]->bad) fprintf(stderr, "cyclone_peer: first bad field: %s\n", all[i]->first_error);
    if (all[i]->received < all[i]->wanted || all[i]->bad) ok = 0;
  }
  dds_delete(participant);
  return ok ? 0 : 1;
}
