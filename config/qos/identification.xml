<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS for identification runs over DDS (`stiction excite with transport
  dds-lockstep): the control_loop profiles with one change that matters,
  lossless writers, because the fit reads what the recorder saw on the wire
  and a lost sample is a hole in the data, not just a late one.
    - writers KEEP_ALL instead of KEEP_LAST 1: a sample stays in the writer
      until every reliable reader (the controller and the recorder) has
      acknowledged it; when 4096 are unacknowledged, write() blocks (up to
      1 s) instead of overwriting, so a recorder that falls behind slows the
      lockstep loop down rather than losing samples;
    - data-sharing OFF: with data-sharing a deep writer history stalls Fast
      DDS 2.9.1 when the shared pool wraps (see control_loop.xml); samples
      go through SHM/UDP and are copied into the recorder's own history.
  Readers, deadline (none), liveliness and transports are as in control_loop.xml, so
  the joint's and the controller's fault handling is unchanged. Select with
  the QoS file config/qos/identification.xml, profile identification (excite does).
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
        <transport_id>stiction_id_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <!-- UDPv4 as well, so the same profile still works when a node runs on
           another host (SHM only reaches local participants). -->
      <transport_descriptor>
        <transport_id>stiction_id_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="identification_participant">
      <rtps>
        <name>stiction_identification</name>
        <!-- Exactly the two transports above: listed explicitly (instead of
             relying on the builtin set) so what the loop uses is visible. -->
        <userTransports>
          <transport_id>stiction_id_shm</transport_id>
          <transport_id>stiction_id_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <data_writer profile_name="identification_writer">
      <topic>
        <!-- KEEP_ALL: nothing is overwritten before every reliable reader
             has it (see the header). The types have no key: one instance. -->
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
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
            <sec>1</sec>
            <nanosec>0</nanosec>
          </max_blocking_time>
        </reliability>
        <!-- VOLATILE: a late joiner must not receive stale states/commands
             from before it started; every sample is only meaningful for the
             cycle it answers. -->
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <!-- No deadline (infinite), as control_loop.xml: a finite one woke the
             event thread on every write and reception, and nothing acts on a miss
             (the safe state comes from the command timeout and the lease). -->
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
        <!-- OFF: see the header. -->
        <data_sharing>
          <kind>OFF</kind>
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
      <!-- The history grows on demand up to max_samples. -->
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="identification_reader">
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
        <!-- No requested deadline, as control_loop.xml. -->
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
        <!-- Data-sharing OFF, as on the writer side. -->
        <data_sharing>
          <kind>OFF</kind>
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
