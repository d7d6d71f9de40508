# mirage-bridge with the BARN worlds baked in, for places where a volume is awkward (a
# Kubernetes Job, a demo). The build context is the repository's BARN folder, data/barn:
#
#   docker build -f docker/bridge-barn.Dockerfile -t mirage-bridge-barn data/barn
#
# (BRIDGE_IMAGE: the mirage-bridge image to start from, built from docker/Dockerfile.)
ARG BRIDGE_IMAGE=localhost/mirage-bridge:latest
FROM ${BRIDGE_IMAGE}
COPY containment_walls.txt /data/barn/
COPY worlds/ /data/barn/worlds/
