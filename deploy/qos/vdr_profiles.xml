<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS of VDR Grasp, one place for the whole system (docs/qos.md explains each choice).
  Profiles "<class>.writer" / "<class>.reader" for the classes stream, state, event and lockstep;
  a topic can override its class with "<Topic>.<class>.writer" / "<Topic>.<class>.reader"
  (Topic without the "vdr/" prefix, e.g. "HandState.stream.reader").
  Data-sharing is off everywhere: on 2 cores it made reliable latency worse, and it would
  bypass the transport that injects the space link's delay.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>vdr.udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <!-- UDP only: no shared-memory segments to leave behind, and the same path a link
         transport chains onto. Lease well above the announcement period. -->
    <participant profile_name="vdr.participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>vdr.udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- stream: the 100 Hz pipeline. Only the newest sample matters; a late one is replaced
         by the next. Deadline: 2 periods at 100 Hz. -->
    <data_writer profile_name="stream.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>20000000</nanosec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <!-- Readers keep the last 4: a stage whose process waited up to 4 periods for a core
         (1 kHz on 2 cores) still handles every sample, oldest first (docs/qos.md). -->
    <data_reader profile_name="stream.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>20000000</nanosec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!-- state: the object's parent frame and pose. Reliable, a late joiner gets the current
         value, one owner (the grasp service, strength 10). Liveliness by topic with a 250 ms
         lease: a writer that dies is dead to its readers within the lease, and ownership moves
         to a restarted or standby grasp service (the participant's 10 s lease would hold it
         that long); the service skeleton asserts it four times a lease when nothing is
         written. The readers request the same: Fast DDS 2.9 watches a writer's liveliness at a
         reader (and moves ownership on when it is lost) only when the reader requests a finite
         lease. The lease is the same in every tier, so that a reader outside the link (a tool)
         matches the writers of any tier (docs/qos.md). -->
    <data_writer profile_name="state.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="state.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!-- event: every grasp transition, none lost, late joiners get the history. -->
    <data_writer profile_name="event.writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>2500</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="event.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>2500</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!-- lockstep: every stream sample delivered, in order, to readers that joined late too.
         For tests and reproducible runs; the writer blocks (up to 1 s) rather than drop. -->
    <data_writer profile_name="lockstep.writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>4000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="lockstep.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>4000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!-- monitor: tools that watch any topic. Best effort and volatile with no deadline, so it
         matches writers of every class without changing what they do. -->
    <data_reader profile_name="monitor.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- ==================================================================================
         Link tiers (docs/qos.md, "Crossing the space link"). A participant on a space link
         takes "<Topic>.<class>.<tier>.<role>", then "<class>.<tier>.<role>", before the
         profiles above; its tier is the first whose latest one-way arrival (delay + jitter)
         covers the link's: geo 0.30 s, iss 0.60 s, moon 1.50 s, etsvii 4.00 s. Only policies
         that do not take part in matching differ from the base profiles, except the readers'
         deadline, which is longer than any writer offers (offered <= requested): a participant
         on the link and one off it still match.
         ================================================================================== -->
    <!-- geo: latest one-way arrival 0.30 s, round trip 0.60 s. -->
    <!-- Stream readers: the deadline tolerates the tier's jitter (20 ms + 2 x 1.5 x jitter). -->
    <data_reader profile_name="stream.geo.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>50000000</nanosec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- Commands: a HandCommand older than the latest arrival + 50 ms is stale and dropped
         (lifespan at the reader, against the glove's source stamp) rather than acted on late. -->
    <data_reader profile_name="HandCommand.stream.geo.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>50000000</nanosec></period></deadline>
        <lifespan><duration><nanosec>350000000</nanosec></duration></lifespan>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- State: every update of the object reaches the other side. History holds
         rate x (round trip + heartbeat) x 1.5 = 100 Hz x (0.60 + 0.1) s x 1.5 = 110
         samples on both ends, so nothing is overwritten before it is acknowledged or taken. -->
    <data_writer profile_name="state.geo.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>110</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>440</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>110</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="state.geo.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>110</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>440</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>110</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- iss: latest one-way arrival 0.60 s, round trip 1.20 s. -->
    <!-- Stream readers: the deadline tolerates the tier's jitter (20 ms + 2 x 1.5 x jitter). -->
    <data_reader profile_name="stream.iss.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>170000000</nanosec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- Commands: a HandCommand older than the latest arrival + 50 ms is stale and dropped
         (lifespan at the reader, against the glove's source stamp) rather than acted on late. -->
    <data_reader profile_name="HandCommand.stream.iss.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>170000000</nanosec></period></deadline>
        <lifespan><duration><nanosec>650000000</nanosec></duration></lifespan>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- State: every update of the object reaches the other side. History holds
         rate x (round trip + heartbeat) x 1.5 = 100 Hz x (1.20 + 0.1) s x 1.5 = 200
         samples on both ends, so nothing is overwritten before it is acknowledged or taken. -->
    <data_writer profile_name="state.iss.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>800</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>200</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="state.iss.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>800</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>200</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- moon: latest one-way arrival 1.50 s, round trip 3.00 s. -->
    <!-- Stream readers: the deadline tolerates the tier's jitter (20 ms + 2 x 1.5 x jitter). -->
    <data_reader profile_name="stream.moon.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>80000000</nanosec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- Commands: a HandCommand older than the latest arrival + 50 ms is stale and dropped
         (lifespan at the reader, against the glove's source stamp) rather than acted on late. -->
    <data_reader profile_name="HandCommand.stream.moon.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>80000000</nanosec></period></deadline>
        <lifespan><duration><sec>1</sec><nanosec>550000000</nanosec></duration></lifespan>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- State: every update of the object reaches the other side. History holds
         rate x (round trip + heartbeat) x 1.5 = 100 Hz x (3.00 + 0.1) s x 1.5 = 500
         samples on both ends, so nothing is overwritten before it is acknowledged or taken. -->
    <data_writer profile_name="state.moon.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>500</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>2000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>500</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="state.moon.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>500</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>2000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>500</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- etsvii: latest one-way arrival 4.00 s, round trip 8.00 s. -->
    <!-- Stream readers: the deadline tolerates the tier's jitter (20 ms + 2 x 1.5 x jitter). -->
    <data_reader profile_name="stream.etsvii.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>320000000</nanosec></period></deadline>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- Commands: a HandCommand older than the latest arrival + 50 ms is stale and dropped
         (lifespan at the reader, against the glove's source stamp) rather than acted on late. -->
    <data_reader profile_name="HandCommand.stream.etsvii.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>320000000</nanosec></period></deadline>
        <lifespan><duration><sec>4</sec><nanosec>50000000</nanosec></duration></lifespan>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- State: every update of the object reaches the other side. History holds
         rate x (round trip + heartbeat) x 1.5 = 100 Hz x (8.00 + 0.1) s x 1.5 = 1200
         samples on both ends, so nothing is overwritten before it is acknowledged or taken. -->
    <data_writer profile_name="state.etsvii.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1200</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4800</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>1200</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="state.etsvii.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1200</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4800</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>1200</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
