/* A ROS 2 robot that stiction did not write: a plain Eclipse Cyclone DDS (C
 * API) program that plays a two-joint ros2_control robot with its own
 * friction plant, for `stiction control --interface ros2` to drive. Nothing
 * of stiction is linked or included; the wire types come from the same
 * idl/ros2/ copies (ROS 2's type names, through Cyclone's idlc).
 *
 *   cyclone_ros2_robot [--domain N] [--joints A,B] [--reverse]
 *                      [--joint-states-topic T] [--controller NAME]
 *                      [--command-topic T] [--duration S] [--csv FILE]
 *                      [--answer-wait-ms W] [--command-timeout-ms T]
 *                      [--wait-controller S] [--settle-ms S]
 *                      [--counts-per-rev N] [--substeps N] [--stamp sim|wall]
 *   cyclone_ros2_robot --print-plant [--counts-per-rev N]
 *
 * What it plays, per 2 ms cycle k (500 Hz, paced on CLOCK_MONOTONIC), as a
 * ros2_control hardware loop with joint_state_broadcaster and an
 * effort_controllers/JointGroupEffortController whose `joints` are --joints:
 *   1. publish sensor_msgs/msg/JointState on rt/joint_states (DDS type
 *      sensor_msgs::msg::dds_::JointState_): header.stamp (simulated time
 *      k·2 ms from 0, as with use_sim_time; --stamp wall: the system clock
 *      at the start plus k·2 ms), name, position (the encoder reading),
 *      velocity, effort (the effort applied over the last cycle). The names
 *      are listed in --joints order, or reversed with --reverse (a
 *      broadcaster lists joints in its own order; a client must map by name).
 *   2. wait up to --answer-wait-ms (default 1.5) for an effort command
 *      received after that state (std_msgs/msg/Float64MultiArray on
 *      rt/<controller>/commands, data[i] for the i-th of --joints) — only
 *      while a controller answers: a command writer is matched and the last
 *      valid command is not older than the timeout — then
 *   3. apply the newest valid command over the period (zero-order hold).
 * A command whose data has not exactly one value per joint, or a non-finite
 * value, is rejected (counted, never applied). The newest valid command is
 * held; once it is older than --command-timeout-ms (default 50; a hardware
 * watchdog, which the JointGroupEffortController itself does not have) the
 * effort goes to zero until a valid command comes (counted as a timeout).
 * Before any command the effort is zero. With a long --answer-wait-ms the
 * robot steps only when answered (or when the wait ends): a synchronous
 * robot, whose loop does not depend on the host's scheduling.
 *
 * The plant, per joint, written from the equations (LuGre friction,
 * Canudas de Wit et al. 1995), the same model and values as the stiction
 * joint tests/ecosystem/data/cyclone_ros2_robot_joint.yaml:
 *
 *   M θ̈ = u − F − C θ̇,  u = clamp(τ, −τmax, τmax)
 *   F = σ0 z + σ1 ż + σ2 θ̇
 *   ż = θ̇ − σ0 |θ̇| z / g(θ̇),   g(v) = Fc + (Fs − Fc) exp(−(v / vs)²)
 *
 *   M = 0.02 kg·m², C = 0, σ0 = 2000 N·m/rad, σ1 = 2.0 N·m·s/rad,
 *   σ2 = 0.3 N·m·s/rad, Fc = 0.85 N·m, Fs = 1.2 N·m, vs = 0.01 rad/s,
 *   τmax = 10 N·m (both joints alike).
 *
 * Integrated with classical fourth-order Runge-Kutta on (θ, θ̇, z) in
 * --substeps (default 40, h = 50 µs) fixed sub-steps of the 2 ms period with
 * u held. (The bristle equation is stiff at speed: rate σ0|v|/g ≈ 2.4e3·|v|
 * 1/s; RK4 is stable for h·rate < 2.78, i.e. up to |v| ≈ 23 rad/s at 50 µs.)
 * The encoder: position = round(θ / q)·q, q = 2π / --counts-per-rev (0, the
 * default: the exact θ). A non-finite plant state ends the run (exit 1).
 *
 * QoS, as a ros2_control robot offers: the joint states are written
 * reliable, volatile, keep last 10 (rclcpp's default; joint_state_broadcaster
 * publishes with SystemDefaultsQoS), the commands read best effort, volatile,
 * keep last 10 (forward_command_controller's SystemDefaultsQoS subscription;
 * it matches reliable and best-effort writers). The network configuration
 * comes from CYCLONEDDS_URI.
 *
 * --wait-controller S: before the first cycle, wait up to S s for a reader
 * of the joint states and a writer of the commands (then --settle-ms, default
 * 500, for the peer to match back); 0 (the default) starts at once.
 * --duration S (default 10): simulated seconds. --csv FILE: one row per
 * cycle, at the time the effort is applied:
 *   time_s, then per joint (in --joints order) <name>_position_rad (true θ),
 *   <name>_velocity_rad_s, <name>_effort_nm (applied over [t, t + 2 ms)),
 *   <name>_command_age_s (how long ago the applied command was received,
 *   wall clock; nan: none yet)
 * At the end one summary line on stdout. SIGINT/SIGTERM end the run early
 * (the CSV is written). Exit 0 after the duration, 1 on a plant or DDS error
 * during the run, 2 on bad arguments or a DDS set-up error, 3 when
 * --wait-controller ran out.
 *
 * --print-plant: print the joint this program simulates, one `key value` line
 * per constant under the key of a stiction joint file (friction.sigma0_nm_rad
 * for σ0, ...; plus servo_period_s, the scenario's), from kPlant itself, and
 * exit 0 without touching DDS. Ros2Emulator.RobotSimulatesTheJointOfItsStiction
 * File holds it against data/cyclone_ros2_robot_joint.yaml. */

#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "sensor_msgs/msg/JointState.h"
#include "std_msgs/msg/Float64MultiArray.h"

#define NJ 2
#define PERIOD_NS 2000000LL /* 500 Hz */
#define MAX_TAKE 16

static volatile sig_atomic_t g_stop = 0; /* set by the signal handler only */
static void OnSignal(int sig) {
  (void)sig;
  g_stop = 1;
}

/* ---- the plant ---------------------------------------------------------- */

typedef struct {
  double inertia_kg_m2;
  double viscous_nm_s_rad;
  double sigma0_nm_rad;
  double sigma1_nm_s_rad;
  double sigma2_nm_s_rad;
  double coulomb_nm;
  double static_nm;
  double stribeck_velocity_rad_s;
  double torque_limit_nm;
} Plant;

typedef struct {
  double position_rad;
  double velocity_rad_s;
  double bristle_rad; /* z */
} PlantState;

static const Plant kPlant = {0.02, 0.0, 2000.0, 2.0, 0.3, 0.85, 1.2, 0.01, 10.0};

/* d/dt (θ, θ̇, z) at `s` with the input u held. */
static void Derivative(const Plant* p, const PlantState* s, double u_nm, PlantState* d) {
  const double v = s->velocity_rad_s;
  const double r = v / p->stribeck_velocity_rad_s;
  const double g = p->coulomb_nm + (p->static_nm - p->coulomb_nm) * exp(-r * r);
  const double z_dot = v - p->sigma0_nm_rad * fabs(v) * s->bristle_rad / g;
  const double friction =
      p->sigma0_nm_rad * s->bristle_rad + p->sigma1_nm_s_rad * z_dot + p->sigma2_nm_s_rad * v;
  d->position_rad = v;
  d->velocity_rad_s = (u_nm - friction - p->viscous_nm_s_rad * v) / p->inertia_kg_m2;
  d->bristle_rad = z_dot;
}

static void Axpy(const PlantState* s, double h, const PlantState* d, PlantState* out) {
  out->position_rad = s->position_rad + h * d->position_rad;
  out->velocity_rad_s = s->velocity_rad_s + h * d->velocity_rad_s;
  out->bristle_rad = s->bristle_rad + h * d->bristle_rad;
}

/* One period of `period_s` with τ held, in `substeps` RK4 steps. */
static void StepPlant(const Plant* p, PlantState* s, double tau_nm, double period_s, int substeps) {
  double u = tau_nm;
  if (u > p->torque_limit_nm) u = p->torque_limit_nm;
  if (u < -p->torque_limit_nm) u = -p->torque_limit_nm;
  const double h = period_s / substeps;
  for (int i = 0; i < substeps; ++i) {
    PlantState k1, k2, k3, k4, tmp;
    Derivative(p, s, u, &k1);
    Axpy(s, 0.5 * h, &k1, &tmp);
    Derivative(p, &tmp, u, &k2);
    Axpy(s, 0.5 * h, &k2, &tmp);
    Derivative(p, &tmp, u, &k3);
    Axpy(s, h, &k3, &tmp);
    Derivative(p, &tmp, u, &k4);
    s->position_rad +=
        h / 6.0 *
        (k1.position_rad + 2.0 * k2.position_rad + 2.0 * k3.position_rad + k4.position_rad);
    s->velocity_rad_s +=
        h / 6.0 *
        (k1.velocity_rad_s + 2.0 * k2.velocity_rad_s + 2.0 * k3.velocity_rad_s + k4.velocity_rad_s);
    s->bristle_rad +=
        h / 6.0 * (k1.bristle_rad + 2.0 * k2.bristle_rad + 2.0 * k3.bristle_rad + k4.bristle_rad);
  }
}

static double Clamp(double x, double limit) {
  return x > limit ? limit : (x < -limit ? -limit : x);
}

/* ---- options ------------------------------------------------------------ */

typedef struct {
  long domain;
  char* joints[NJ];
  int reverse;
  const char* states_topic;
  char command_topic[256];
  double duration_s;
  const char* csv;
  double answer_wait_s;
  double command_timeout_s;
  double wait_controller_s;
  double settle_s;
  long counts_per_rev;
  long substeps;
  int wall_stamp;
  int print_plant;
} Options;

static int Usage(const char* argv0, const char* why, const char* arg) {
  fprintf(stderr, "cyclone_ros2_robot: %s%s%s%s\n", why, arg ? " '" : "", arg ? arg : "",
          arg ? "'" : "");
  fprintf(stderr,
          "usage: %s [--domain N] [--joints A,B] [--reverse] [--joint-states-topic T]\n"
          "  [--controller NAME | --command-topic T] [--duration S] [--csv FILE]\n"
          "  [--answer-wait-ms W] [--command-timeout-ms T] [--wait-controller S]\n"
          "  [--settle-ms S] [--counts-per-rev N] [--substeps N] [--stamp sim|wall]\n"
          "   or: %s --print-plant [--counts-per-rev N]\n",
          argv0, argv0);
  return 2;
}

static int ParseDouble(const char* s, double min_exclusive, double* out) {
  char* end = NULL;
  errno = 0;
  const double v = strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !isfinite(v) || !(v > min_exclusive)) return 0;
  *out = v;
  return 1;
}

static int ParseLong(const char* s, long min, long max, long* out) {
  char* end = NULL;
  errno = 0;
  const long v = strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < min || v > max) return 0;
  *out = v;
  return 1;
}

static int ParseOptions(int argc, char** argv, Options* o) {
  static char default_a[] = "joint1", default_b[] = "joint2";
  o->domain = 0;
  o->joints[0] = default_a;
  o->joints[1] = default_b;
  o->reverse = 0;
  o->states_topic = "rt/joint_states";
  snprintf(o->command_topic, sizeof o->command_topic, "rt/effort_controller/commands");
  o->duration_s = 10.0;
  o->csv = NULL;
  o->answer_wait_s = 1.5e-3;
  o->command_timeout_s = 50e-3;
  o->wait_controller_s = 0.0;
  o->settle_s = 0.5;
  o->counts_per_rev = 0;
  o->substeps = 40;
  o->wall_stamp = 0;
  o->print_plant = 0;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (strcmp(a, "--reverse") == 0) {
      o->reverse = 1;
      continue;
    }
    if (strcmp(a, "--print-plant") == 0) {
      o->print_plant = 1;
      continue;
    }
    if (i + 1 >= argc) return Usage(argv[0], "missing value or unknown option", a);
    char* v = argv[++i];
    double ms = 0.0;
    if (strcmp(a, "--domain") == 0) {
      if (!ParseLong(v, 0, 232, &o->domain)) return Usage(argv[0], "--domain must be 0..232:", v);
    } else if (strcmp(a, "--joints") == 0) {
      char* comma = strchr(v, ',');
      if (comma == NULL || comma == v || comma[1] == '\0' || strchr(comma + 1, ',') != NULL) {
        return Usage(argv[0], "--joints takes two non-empty names A,B:", v);
      }
      *comma = '\0';
      o->joints[0] = v;
      o->joints[1] = comma + 1;
      if (strcmp(o->joints[0], o->joints[1]) == 0)
        return Usage(argv[0], "--joints names must differ:", v);
    } else if (strcmp(a, "--joint-states-topic") == 0) {
      if (*v == '\0') return Usage(argv[0], "--joint-states-topic must not be empty", NULL);
      o->states_topic = v;
    } else if (strcmp(a, "--controller") == 0) {
      if (*v == '\0' || strlen(v) > 200) return Usage(argv[0], "bad --controller", v);
      snprintf(o->command_topic, sizeof o->command_topic, "rt/%s/commands", v);
    } else if (strcmp(a, "--command-topic") == 0) {
      if (*v == '\0' || strlen(v) > 250) return Usage(argv[0], "bad --command-topic", v);
      snprintf(o->command_topic, sizeof o->command_topic, "%s", v);
    } else if (strcmp(a, "--duration") == 0) {
      if (!ParseDouble(v, 0.0, &o->duration_s)) return Usage(argv[0], "--duration must be > 0:", v);
    } else if (strcmp(a, "--csv") == 0) {
      o->csv = v;
    } else if (strcmp(a, "--answer-wait-ms") == 0) {
      if (!ParseDouble(v, -1e-300, &ms)) return Usage(argv[0], "--answer-wait-ms must be >= 0:", v);
      o->answer_wait_s = ms * 1e-3;
    } else if (strcmp(a, "--command-timeout-ms") == 0) {
      if (!ParseDouble(v, 0.0, &ms)) return Usage(argv[0], "--command-timeout-ms must be > 0:", v);
      o->command_timeout_s = ms * 1e-3;
    } else if (strcmp(a, "--wait-controller") == 0) {
      if (!ParseDouble(v, -1e-300, &o->wait_controller_s))
        return Usage(argv[0], "--wait-controller must be >= 0:", v);
    } else if (strcmp(a, "--settle-ms") == 0) {
      if (!ParseDouble(v, -1e-300, &ms)) return Usage(argv[0], "--settle-ms must be >= 0:", v);
      o->settle_s = ms * 1e-3;
    } else if (strcmp(a, "--counts-per-rev") == 0) {
      if (!ParseLong(v, 0, 1L << 40, &o->counts_per_rev))
        return Usage(argv[0], "--counts-per-rev must be >= 0:", v);
    } else if (strcmp(a, "--substeps") == 0) {
      if (!ParseLong(v, 1, 100000, &o->substeps))
        return Usage(argv[0], "--substeps must be 1..100000:", v);
    } else if (strcmp(a, "--stamp") == 0) {
      if (strcmp(v, "sim") == 0) {
        o->wall_stamp = 0;
      } else if (strcmp(v, "wall") == 0) {
        o->wall_stamp = 1;
      } else {
        return Usage(argv[0], "--stamp must be sim or wall:", v);
      }
    } else {
      return Usage(argv[0], "unknown option", a);
    }
  }
  return 0;
}

/* ---- time --------------------------------------------------------------- */

static int64_t MonotonicNs(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (int64_t)t.tv_sec * 1000000000LL + t.tv_nsec;
}

static int64_t RealtimeNs(void) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return (int64_t)t.tv_sec * 1000000000LL + t.tv_nsec;
}

static void SleepUntil(int64_t monotonic_ns) {
  struct timespec t;
  t.tv_sec = (time_t)(monotonic_ns / 1000000000LL);
  t.tv_nsec = (long)(monotonic_ns % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, NULL) == EINTR && !g_stop) {
  }
}

/* ---- the commands ------------------------------------------------------- */

typedef struct {
  double effort_nm[NJ]; /* the newest valid command, data[i] for joints[i] */
  int have;             /* a valid command was ever received */
  int64_t received_ns;  /* when (monotonic) */
  uint64_t received, accepted, wrong_length, not_finite;
} Commands;

/* Takes every command waiting on `reader`; returns how many valid ones came,
 * or a negative DDS return code. */
static int TakeCommands(dds_entity_t reader, Commands* c) {
  void* samples[MAX_TAKE] = {NULL};
  dds_sample_info_t infos[MAX_TAKE];
  int valid = 0;
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, MAX_TAKE, MAX_TAKE);
    if (n < 0) return (int)n;
    if (n == 0) return valid;
    const int64_t now = MonotonicNs();
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const std_msgs_msg_dds__Float64MultiArray_* m = samples[i];
      ++c->received;
      if (m->data._length != NJ) {
        if (c->wrong_length++ == 0)
          fprintf(stderr,
                  "cyclone_ros2_robot: command with %u value(s) for %d joints rejected "
                  "(further ones counted)\n",
                  m->data._length, NJ);
        continue;
      }
      int finite = 1;
      for (int j = 0; j < NJ; ++j) finite = finite && isfinite(m->data._buffer[j]);
      if (!finite) {
        if (c->not_finite++ == 0)
          fprintf(stderr,
                  "cyclone_ros2_robot: non-finite command rejected (further ones counted)\n");
        continue;
      }
      for (int j = 0; j < NJ; ++j) c->effort_nm[j] = m->data._buffer[j];
      c->have = 1;
      c->received_ns = now;
      ++c->accepted;
      ++valid;
    }
    dds_return_loan(reader, samples, n);
  }
}

/* --print-plant: the simulated joint under a stiction joint file's keys. The
 * plant has no stiffness, gravity or encoder noise: those are printed as the
 * 0 they are, so a joint file that sets them no longer describes this robot. */
static void PrintPlant(const Plant* p, const Options* o) {
  printf("servo_period_s %.17g\n", (double)PERIOD_NS * 1e-9);
  printf("inertia_kg_m2 %.17g\n", p->inertia_kg_m2);
  printf("viscous_nm_s_rad %.17g\n", p->viscous_nm_s_rad);
  printf("stiffness_nm_rad 0\n");
  printf("gravity_nm 0\n");
  printf("torque_limit_nm %.17g\n", p->torque_limit_nm);
  printf("friction.model lugre\n");
  printf("friction.sigma0_nm_rad %.17g\n", p->sigma0_nm_rad);
  printf("friction.sigma1_nm_s_rad %.17g\n", p->sigma1_nm_s_rad);
  printf("friction.sigma2_nm_s_rad %.17g\n", p->sigma2_nm_s_rad);
  printf("friction.coulomb_nm %.17g\n", p->coulomb_nm);
  printf("friction.static_nm %.17g\n", p->static_nm);
  printf("friction.stribeck_velocity_rad_s %.17g\n", p->stribeck_velocity_rad_s);
  printf("encoder.counts_per_rev %ld\n", o->counts_per_rev);
  printf("encoder.noise_std_rad 0\n");
}

static int Fail(const char* what, dds_return_t rc) {
  fprintf(stderr, "cyclone_ros2_robot: %s: %s\n", what, dds_strretcode(rc));
  return 2;
}

int main(int argc, char** argv) {
  Options o;
  const int bad = ParseOptions(argc, argv, &o);
  if (bad != 0) return bad;
  setvbuf(stdout, NULL, _IOLBF, 0);
  if (o.print_plant) {
    PrintPlant(&kPlant, &o);
    return 0;
  }
  FILE* csv = NULL;
  if (o.csv != NULL) {
    csv = fopen(o.csv, "w");
    if (csv == NULL) {
      fprintf(stderr, "cyclone_ros2_robot: cannot write --csv '%s': %s\n", o.csv, strerror(errno));
      return 2;
    }
    fprintf(csv, "time_s");
    for (int j = 0; j < NJ; ++j) {
      const char* n = o.joints[j];
      fprintf(csv, ",%s_position_rad,%s_velocity_rad_s,%s_effort_nm,%s_command_age_s", n, n, n, n);
    }
    fprintf(csv, "\n");
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  const dds_entity_t participant = dds_create_participant((dds_domainid_t)o.domain, NULL, NULL);
  if (participant < 0) {
    if (csv) fclose(csv);
    return Fail("dds_create_participant", participant);
  }
  int status = 2;
  const dds_entity_t state_topic = dds_create_topic(
      participant, &sensor_msgs_msg_dds__JointState__desc, o.states_topic, NULL, NULL);
  if (state_topic < 0) {
    status = Fail("dds_create_topic (joint states)", state_topic);
    goto done;
  }
  const dds_entity_t command_topic = dds_create_topic(
      participant, &std_msgs_msg_dds__Float64MultiArray__desc, o.command_topic, NULL, NULL);
  if (command_topic < 0) {
    status = Fail("dds_create_topic (commands)", command_topic);
    goto done;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t writer = dds_create_writer(participant, state_topic, qos, NULL);
  dds_reset_qos(qos);
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t reader = dds_create_reader(participant, command_topic, qos, NULL);
  dds_delete_qos(qos);
  if (writer < 0) {
    status = Fail("dds_create_writer", writer);
    goto done;
  }
  if (reader < 0) {
    status = Fail("dds_create_reader", reader);
    goto done;
  }
  dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
  const dds_entity_t waitset = dds_create_waitset(participant);
  if (waitset < 0) {
    status = Fail("dds_create_waitset", waitset);
    goto done;
  }
  dds_waitset_attach(waitset, reader, reader);
  fprintf(stderr,
          "# cyclone_ros2_robot: domain %ld, joints %s,%s (listed %s in the states), states on "
          "%s, efforts from %s\n",
          o.domain, o.joints[0], o.joints[1], o.reverse ? "reversed" : "in this order",
          o.states_topic, o.command_topic);

  if (o.wait_controller_s > 0.0) {
    const int64_t until = MonotonicNs() + (int64_t)(o.wait_controller_s * 1e9);
    int matched = 0;
    while (!g_stop && MonotonicNs() < until) {
      dds_publication_matched_status_t pm;
      dds_subscription_matched_status_t sm;
      dds_get_publication_matched_status(writer, &pm);
      dds_get_subscription_matched_status(reader, &sm);
      if (pm.current_count > 0 && sm.current_count > 0) {
        matched = 1;
        break;
      }
      dds_sleepfor(DDS_MSECS(10));
    }
    if (!matched) {
      fprintf(stderr, "cyclone_ros2_robot: no controller matched %s and %s within %g s\n",
              o.states_topic, o.command_topic, o.wait_controller_s);
      status = 3;
      goto done;
    }
    fprintf(stderr, "# matched\n");
    dds_sleepfor((dds_duration_t)(o.settle_s * 1e9));
  }

  {
    PlantState plant[NJ];
    memset(plant, 0, sizeof plant);
    Commands cmd;
    memset(&cmd, 0, sizeof cmd);
    const double q_rad = o.counts_per_rev > 0 ? 6.283185307179586 / (double)o.counts_per_rev : 0.0;
    const double period_s = (double)PERIOD_NS * 1e-9;
    const uint64_t cycles = (uint64_t)llround(o.duration_s / period_s);
    const int64_t answer_wait_ns = (int64_t)(o.answer_wait_s * 1e9);
    const int64_t timeout_ns = (int64_t)(o.command_timeout_s * 1e9);
    const int64_t stamp_base_ns = o.wall_stamp ? RealtimeNs() : 0;
    /* The message's buffers live here; nothing is allocated per cycle. */
    char* names[NJ];
    double position[NJ], velocity[NJ], effort[NJ] = {0.0, 0.0};
    int order[NJ];
    for (int i = 0; i < NJ; ++i) order[i] = o.reverse ? NJ - 1 - i : i;
    for (int i = 0; i < NJ; ++i) names[i] = o.joints[order[i]];
    static char empty[] = "";
    sensor_msgs_msg_dds__JointState_ m;
    memset(&m, 0, sizeof m);
    m.header.frame_id = empty;
    m.name._buffer = names;
    m.position._buffer = position;
    m.velocity._buffer = velocity;
    m.effort._buffer = effort;
    m.name._length = m.name._maximum = m.position._length = m.position._maximum =
        m.velocity._length = m.velocity._maximum = m.effort._length = m.effort._maximum = NJ;
    double applied[NJ] = {0.0, 0.0};
    uint64_t answered = 0, unanswered = 0, timeouts = 0, zero_cycles = 0, late_wakeups = 0;
    int timed_out = 0;
    uint64_t k = 0;
    status = 0;
    const int64_t start_ns = MonotonicNs();
    for (; k < cycles && !g_stop; ++k) {
      const int64_t tick_ns = start_ns + (int64_t)k * PERIOD_NS;
      SleepUntil(tick_ns);
      const int64_t woke_ns = MonotonicNs();
      if (woke_ns - tick_ns > PERIOD_NS) ++late_wakeups;
      /* Commands that came between the last window and this state: newest. */
      if (TakeCommands(reader, &cmd) < 0) {
        status = 1;
        break;
      }
      const int64_t stamp_ns = stamp_base_ns + (int64_t)k * PERIOD_NS;
      m.header.stamp.sec = (int32_t)(stamp_ns / 1000000000LL);
      m.header.stamp.nanosec = (uint32_t)(stamp_ns % 1000000000LL);
      for (int i = 0; i < NJ; ++i) {
        const PlantState* s = &plant[order[i]];
        position[i] = q_rad > 0.0 ? floor(s->position_rad / q_rad + 0.5) * q_rad : s->position_rad;
        velocity[i] = s->velocity_rad_s;
        effort[i] = applied[order[i]];
      }
      const dds_return_t wrc = dds_write(writer, &m);
      if (wrc < 0) {
        Fail("dds_write", wrc);
        status = 1;
        break;
      }
      /* The answer window: a valid command received after this state. Only
       * while a controller is there to answer: a command writer is matched
       * and it has not yet gone quiet past the timeout. */
      const int64_t written_ns = MonotonicNs();
      dds_subscription_matched_status_t sm;
      dds_get_subscription_matched_status(reader, &sm);
      const int waiting =
          sm.current_count > 0 && (!cmd.have || written_ns - cmd.received_ns <= timeout_ns);
      int got = 0;
      for (;;) {
        const int r = TakeCommands(reader, &cmd);
        if (r < 0) break;
        if (r > 0 && cmd.received_ns >= written_ns) {
          got = 1;
          break;
        }
        const int64_t now = MonotonicNs();
        if (!waiting || now - written_ns >= answer_wait_ns || g_stop) break;
        dds_waitset_wait(waitset, NULL, 0, written_ns + answer_wait_ns - now);
      }
      if (got) {
        ++answered;
      } else {
        ++unanswered;
      }
      const int64_t apply_ns = MonotonicNs();
      const int fresh = cmd.have && apply_ns - cmd.received_ns <= timeout_ns;
      if (cmd.have && !fresh && !timed_out) {
        ++timeouts;
        fprintf(stderr,
                "cyclone_ros2_robot: no valid command for %.0f ms (timeout %.0f ms) at t = "
                "%.3f s: zero effort\n",
                (double)(apply_ns - cmd.received_ns) * 1e-6, o.command_timeout_s * 1e3,
                (double)k * period_s);
      }
      timed_out = cmd.have && !fresh;
      if (!fresh) ++zero_cycles;
      for (int j = 0; j < NJ; ++j) {
        applied[j] = fresh ? Clamp(cmd.effort_nm[j], kPlant.torque_limit_nm) : 0.0;
      }
      if (csv != NULL) {
        fprintf(csv, "%.6f", (double)k * period_s);
        const double age = cmd.have ? (double)(apply_ns - cmd.received_ns) * 1e-9 : NAN;
        for (int j = 0; j < NJ; ++j) {
          fprintf(csv, ",%.17g,%.17g,%.17g,%.6g", plant[j].position_rad, plant[j].velocity_rad_s,
                  applied[j], age);
        }
        fprintf(csv, "\n");
      }
      int finite = 1;
      for (int j = 0; j < NJ; ++j) {
        StepPlant(&kPlant, &plant[j], applied[j], period_s, (int)o.substeps);
        finite = finite && isfinite(plant[j].position_rad) && isfinite(plant[j].velocity_rad_s) &&
                 isfinite(plant[j].bristle_rad);
      }
      if (!finite) {
        fprintf(stderr, "cyclone_ros2_robot: the plant state became non-finite at t = %.3f s\n",
                (double)k * period_s);
        status = 1;
        break;
      }
    }
    printf(
        "cyclone_ros2_robot: %s; cycles %llu, commands received %llu, accepted %llu, "
        "rejected %llu (wrong length %llu, non-finite %llu), answered in the window %llu, "
        "unanswered %llu, timeouts %llu (cycles at zero effort %llu), late wake-ups %llu\n",
        g_stop ? "stopped by a signal" : (status == 0 ? "duration simulated" : "failed"),
        (unsigned long long)k, (unsigned long long)cmd.received, (unsigned long long)cmd.accepted,
        (unsigned long long)(cmd.wrong_length + cmd.not_finite),
        (unsigned long long)cmd.wrong_length, (unsigned long long)cmd.not_finite,
        (unsigned long long)answered, (unsigned long long)unanswered, (unsigned long long)timeouts,
        (unsigned long long)zero_cycles, (unsigned long long)late_wakeups);
  }
done:
  if (csv != NULL && fclose(csv) != 0 && status == 0) {
    fprintf(stderr, "cyclone_ros2_robot: writing --csv failed\n");
    status = 1;
  }
  dds_delete(participant);
  return status;
}
