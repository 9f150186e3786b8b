<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS for hosts without usable shared memory (containers without a shared
  /dev/shm, some CI runners, nodes on different hosts): UDPv4 only, no SHM
  transport, no data-sharing. Otherwise identical to control_loop.xml, so a
  control_loop endpoint and a udp_only endpoint still match (data-sharing and
  transports are not matched QoS; both sides then simply use UDP).

  Profile names differ from control_loop.xml so both files can be loaded in
  one process.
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
      <!-- The only transport: plain UDPv4 (also carries discovery). -->
      <transport_descriptor>
        <transport_id>stiction_udp_only</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="udp_only_participant">
      <rtps>
        <name>stiction_udp_only</name>
        <!-- useBuiltinTransports=false removes the builtin SHM (and UDP)
             transports; only the descriptor above remains. -->
        <userTransports>
          <transport_id>stiction_udp_only</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Same QoS as control_loop_writer (see the reasons there), except
         data-sharing OFF: data-sharing needs a shared memory directory. -->
    <data_writer profile_name="udp_only_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>0</sec>
            <nanosec>1000000</nanosec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <!-- No deadline (infinite), as control_loop.xml: a finite one woke the
             event thread on every write and reception, and nothing acts on a miss
             (the safe state comes from the command timeout and the lease). -->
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
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
        <!-- No shared memory on this host: never try data-sharing. -->
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <times>
        <!-- Fast repair of a lost UDP packet (see control_loop.xml). -->
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
        <nackResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </nackResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_writer>

    <!-- Same QoS as control_loop_reader, except data-sharing OFF. -->
    <data_reader profile_name="udp_only_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <!-- No requested deadline, as control_loop.xml. -->
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>
            <sec>0</sec>
            <nanosec>50000000</nanosec>
          </lease_duration>
        </liveliness>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
