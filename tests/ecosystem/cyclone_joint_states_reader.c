/* A second DDS vendor reading the stiction joint's ROS 2 mirror: an Eclipse
 * Cyclone DDS (C API) reader of sensor_msgs::msg::dds_::JointState_, compiled
 * by idlc from the same idl/ros2/ files fastddsgen compiles for the joint.
 *
 *   cyclone_joint_states_reader DOMAIN TOPIC COUNT TIMEOUT_S
 *
 * Joins DOMAIN with the ROS 2 default reader QoS (reliable, volatile, keep
 * last 10), reads up to COUNT samples of TOPIC within TIMEOUT_S seconds (and
 * stops early once samples have come and then none for 3 s) and prints one
 * CSV line per joint of each sample:
 *
 *   sec,nanosec,frame_id,name,position,velocity,effort
 *
 * (numbers with 17 significant digits, so they read back exactly). Prints
 * "# matched" on stderr when it has matched a writer. Exit 0 when COUNT
 * samples were read, 1 when the time ran out first, 2 on bad arguments or a
 * DDS error. The network configuration comes from CYCLONEDDS_URI. */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "sensor_msgs/msg/JointState.h"

#define MAX_SAMPLES 16

static int Fail(const char* what, dds_return_t rc) {
  fprintf(stderr, "cyclone_joint_states_reader: %s: %s\n", what, dds_strretcode(rc));
  return 2;
}

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: %s DOMAIN TOPIC COUNT TIMEOUT_S\n", argv[0]);
    return 2;
  }
  char* end = NULL;
  const long domain = strtol(argv[1], &end, 10);
  if (*end != '\0' || domain < 0 || domain > 232) {
    fprintf(stderr, "cyclone_joint_states_reader: DOMAIN '%s' must be 0..232\n", argv[1]);
    return 2;
  }
  const char* topic_name = argv[2];
  setvbuf(stdout, NULL, _IOLBF, 0); /* whole lines, even when stderr shares the file */
  const long count = strtol(argv[3], &end, 10);
  if (*end != '\0' || count < 1) {
    fprintf(stderr, "cyclone_joint_states_reader: COUNT '%s' must be >= 1\n", argv[3]);
    return 2;
  }
  const double timeout_s = strtod(argv[4], &end);
  if (*end != '\0' || !(timeout_s > 0.0)) {
    fprintf(stderr, "cyclone_joint_states_reader: TIMEOUT_S '%s' must be > 0\n", argv[4]);
    return 2;
  }

  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) return Fail("dds_create_participant", participant);
  int status = 2;
  const dds_entity_t topic =
      dds_create_topic(participant, &sensor_msgs_msg_dds__JointState__desc, topic_name, NULL, NULL);
  if (topic < 0) {
    status = Fail("dds_create_topic", topic);
    goto done;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) {
    status = Fail("dds_create_reader", reader);
    goto done;
  }
  dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS | DDS_SUBSCRIPTION_MATCHED_STATUS);
  const dds_entity_t waitset = dds_create_waitset(participant);
  dds_waitset_attach(waitset, reader, reader);

  void* samples[MAX_SAMPLES] = {NULL};
  dds_sample_info_t infos[MAX_SAMPLES];
  long got = 0;
  int matched = 0;
  const dds_time_t deadline = dds_time() + (dds_duration_t)(timeout_s * 1e9);
  const dds_duration_t idle_limit = DDS_SECS(3);
  dds_time_t last_sample = 0;
  status = 1;
  while (got < count) {
    const dds_time_t now = dds_time();
    if (now >= deadline) break;
    if (got > 0 && now - last_sample >= idle_limit) break;
    const dds_time_t wake =
        got > 0 && last_sample + idle_limit < deadline ? last_sample + idle_limit : deadline;
    dds_waitset_wait_until(waitset, NULL, 0, wake);
    uint32_t changed = 0;
    dds_take_status(reader, &changed, DDS_SUBSCRIPTION_MATCHED_STATUS);
    if (!matched && (changed & DDS_SUBSCRIPTION_MATCHED_STATUS)) {
      matched = 1;
      fprintf(stderr, "# matched\n");
    }
    const dds_return_t n = dds_take(reader, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
    if (n < 0) {
      status = Fail("dds_take", n);
      goto done;
    }
    for (dds_return_t i = 0; i < n && got < count; ++i) {
      if (!infos[i].valid_data) continue;
      const sensor_msgs_msg_dds__JointState_* m = samples[i];
      for (uint32_t j = 0; j < m->name._length; ++j) {
        const double nan = strtod("nan", NULL);
        printf("%d,%u,%s,%s,%.17g,%.17g,%.17g\n", m->header.stamp.sec, m->header.stamp.nanosec,
               m->header.frame_id, m->name._buffer[j],
               j < m->position._length ? m->position._buffer[j] : nan,
               j < m->velocity._length ? m->velocity._buffer[j] : nan,
               j < m->effort._length ? m->effort._buffer[j] : nan);
      }
      ++got;
      last_sample = dds_time();
    }
    if (n > 0) dds_return_loan(reader, samples, n);
  }
  fflush(stdout);
  if (got >= count) status = 0;
  fprintf(stderr, "# read %ld of %ld samples\n", got, count);
done:
  dds_delete(participant);
  return status;
}
