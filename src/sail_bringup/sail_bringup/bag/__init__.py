"""rosbag2-compatible MCAP recording, replay, recovery, inspection and plots.

Layout (one idea per module):

- :mod:`.errors`: the bag error hierarchy (every bad input raises one of these);
- :mod:`.qos`: QoS profiles <-> rosbag2 ``offered_qos_profiles`` (metadata v9), and the
  recorder's / player's choice of QoS from the offered profiles;
- :mod:`.mcapfile`: one MCAP file written by ``rosbags``' storage writer with a chosen chunk size
  and explicit flushes;
- :mod:`.writer`: :class:`~.writer.BagWriter`, a split/rolling rosbag2 writer (metadata v9);
- :mod:`.reader`: :func:`~.reader.open_bag`, one reader for our bags, real rosbag2 bags (MCAP and
  sqlite3) and bare MCAP files;
- :mod:`.recover`: salvage every complete message of a crashed recording into a new bag;
- :mod:`.info`: the ``ros2 bag info`` style summary;
- :mod:`.selection`: topic selection (explicit list, regex, excludes, remaps);
- :mod:`.pacing`: the player's clock (bag time -> wall time, rate, offset, loop);
- :mod:`.plotdata` and :mod:`.plot`: series extracted from a bag and the PNG panels;
- :mod:`.recorder_node` and :mod:`.player_node`: the only modules that import rclpy.
"""
