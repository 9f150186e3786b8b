<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS for the servo loop: joint state, torque commands, setpoints and
  compensator diagnostics between the joint and the controller nodes.
  Nodes load it through their QoS file option and select
  control_loop_participant / control_loop_writer / control_loop_reader.

  Profile names are unique across config/qos/*.xml so several files can be
  loaded into one process. No profile is marked is_default_profile: QoS is
  always chosen by name, never picked up silently.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- Process-wide (applies to every participant of a process that loads
       this file). USER_DATA_ONLY instead of the default FULL: builtin
       traffic (discovery, liveliness) between participants of one process
       goes through the transports instead of direct intraprocess calls.
       Works around a deadlock in Fast DDS 2.9.1 (eProsima/Fast-DDS PR 3115,
       "Fixing deadlock in WLP"): two participants in one process with
       AUTOMATIC liveliness announce to each other from their event threads
       and lock each other's PDP mutex (ABBA); deleting a writer then hangs.
       User data still takes the intraprocess shortcut. -->
  <library_settings>
    <intraprocess_delivery>USER_DATA_ONLY</intraprocess_delivery>
  </library_settings>
  <profiles>
    <transport_descriptors>
      <!-- Shared memory between processes on one host: the control loop
           normally runs joint and controller on the same machine, and SHM
           avoids the UDP stack (latency, jitter, loopback buffer limits).
           Default segment size (512 KiB) is ample for ~120 byte samples. -->
      <transport_descriptor>
        <transport_id>stiction_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <!-- UDPv4 as well, so the same profile still works when a node runs on
           another host (SHM only reaches local participants). -->
      <transport_descriptor>
        <transport_id>stiction_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="control_loop_participant">
      <rtps>
        <name>stiction_control_loop</name>
        <!-- Exactly the two transports above: listed explicitly (instead of
             relying on the builtin set) so what the loop uses is visible. -->
        <userTransports>
          <transport_id>stiction_shm</transport_id>
          <transport_id>stiction_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <data_writer profile_name="control_loop_writer">
      <topic>
        <!-- KEEP_LAST 1: the loop only ever needs the newest state/command.
             A keep-last writer never blocks on a full history: a new sample
             replaces the old one, so write() stays bounded in real-time mode.
             In lockstep only one sample per topic is in flight (the joint
             waits for the answer before publishing the next state), so depth
             1 loses nothing there.
             A recorder on this writer can lose samples when it falls behind
             (a reliable writer repairs only what it still holds): measured
             25 % of the states lost in a three-lane run on 2 cores. Depth
             2000 would fix that, but with data-sharing Fast DDS 2.9.1 stalls
             the loop when the 2000-slot pool wraps (state 2001, reproducible),
             and without data-sharing the loop ran 2× slower. So the loop keeps
             depth 1, and `compare --transport dds-*` builds its report from
             the nodes' own records (stiction joint/control --record). -->
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <!-- RELIABLE, not best-effort: lockstep needs every command (the
             joint waits for the command answering its last state; one lost
             best-effort packet would stall the run until a timeout and break
             bit-for-bit reproduction of the in-process run). With KEEP_LAST 1
             reliability costs nothing in real-time mode: a lost sample is
             repaired only while it is still the newest one. RELIABLE writers
             also serve the recorder's RELIABLE reader (recorder.xml). -->
        <reliability>
          <kind>RELIABLE</kind>
          <!-- Upper bound on how long write() may block (only on resource
               exhaustion; keep-last normally never blocks). 1 ms = one servo
               period. -->
          <max_blocking_time>
            <sec>0</sec>
            <nanosec>1000000</nanosec>
          </max_blocking_time>
        </reliability>
        <!-- VOLATILE: a late joiner must not receive stale states/commands
             from before it started; every sample is only meaningful for the
             cycle it answers. -->
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <!-- No deadline (infinite, the default), on purpose. A finite one
             makes every write restart the writer's deadline timer and every
             reception the reader's, and each restart wakes the participant's
             event thread: 2 of the 8 context switches of a lockstep cycle
             (perf stat: 8.0 -> 6.2 per cycle). Interleaved A/B with ddsperf
             (bench latency, 3 rounds of 5 s): median round trip 0.90x,
             ratio to ddsperf 2.16 -> 1.57. Nothing in the nodes acts on a
             missed deadline (it was only logged): the joint's safe state
             comes from its own command timeout (--command-timeout-ms) and
             the liveliness lease below, the controller's "joint lost" from
             the lease and its silence timeout. A reader requesting a
             deadline does not match these writers. The same holds for every
             loop profile (control_loop_best_effort, udp_only,
             discovery_client, secure, identification): none has a deadline,
             so any two of them still match. -->
        <!-- AUTOMATIC liveliness with a 50 ms lease: a crashed or hung
             process is noticed by its readers within 50 ms (instead of the
             20 s participant lease), independently of how often it writes.
             Asserted every 20 ms (< lease / 2, so one lost announcement does
             not drop liveliness). Readers must request a lease >= 50 ms. -->
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>50000000</nanosec>
          </lease_duration>
          <announcement_period>
            <sec>0</sec>
            <nanosec>20000000</nanosec>
          </announcement_period>
        </liveliness>
        <!-- SYNCHRONOUS: write() hands the sample to the transport on the
             calling thread; no extra thread hop adds latency or jitter. -->
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
        <!-- Data-sharing AUTOMATIC: used whenever the reader is on the same
             host and the type is bounded (all control-loop types are
             fixed-size), so samples are passed through a shared pool
             without serialization; falls back to the transports otherwise. -->
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
      <times>
        <!-- Heartbeat every 5 ms while a sample is unacknowledged: in
             lockstep there is no next sample to reveal a gap, so a lost
             packet is only repaired after a heartbeat. The default (3 s)
             would stall the lockstep run for seconds. -->
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
        <!-- Answer a NACK at once: repairs must land within a servo cycle. -->
        <nackResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </nackResponseDelay>
      </times>
      <!-- Bounded types: preallocate the history once, so the loop never
           allocates; also required for data-sharing (no dynamic pools). -->
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="control_loop_reader">
      <topic>
        <!-- KEEP_LAST 1: the loop reads the newest sample; an older one that
             was not taken in time is obsolete. -->
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <!-- RELIABLE: requested by the reader so it never matches a
             best-effort writer (which could stall lockstep); a mismatch is
             reported through on_requested_incompatible_qos and the node
             fails fast. -->
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <!-- VOLATILE: matches VOLATILE writers; no history from before the
             reader existed. -->
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <!-- No requested deadline (see the writer: a timer restart, and an
             event-thread wake-up, per received sample). -->
        <!-- Requested AUTOMATIC liveliness, lease 50 ms: equal to what the
             writer offers (requested lease >= offered is required), so
             on_liveliness_changed reports a lost peer within 50 ms. -->
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>50000000</nanosec>
          </lease_duration>
        </liveliness>
        <!-- Data-sharing AUTOMATIC, as on the writer side. -->
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
      <times>
        <!-- Acknowledge heartbeats without delay, so repairs are requested
             within the servo cycle (default 5 ms). -->
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </heartbeatResponseDelay>
      </times>
      <!-- Preallocated: no allocation on reception for bounded types. -->
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
