# The robot bridge (`mirage-bridge`): a robot's sensors and motors <-> the planning servers.
# Each part adds its library below.
