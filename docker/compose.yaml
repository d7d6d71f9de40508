# Mirage on one host: three planning-server replicas and the robot bridge driving the built-in
# simulated robot through a BARN world against all three (round-robin, failover).
#
#   docker compose -f docker/compose.yaml build
#   docker compose -f docker/compose.yaml up -d server-1 server-2 server-3
#   docker compose -f docker/compose.yaml up bridge           # prints the run's outcome
#   docker compose -f docker/compose.yaml down -v
#
# (podman-compose takes the same commands; tests/containers/containers_test.sh runs them.)
# The run's picture, from its trajectory in the bridge-out volume, by the server image's CLI:
#   docker run --rm --entrypoint mirage -v mirage_bridge-out:/out \
#     -v "$PWD/data/barn:/data/barn:ro" localhost/mirage-server:latest render \
#     --trajectory /out/bridge.csv --world /data/barn/worlds/world_001.txt -o /out/bridge.png
# The BARN worlds: MIRAGE_BARN_DIR names the folder (default the repository's data/barn),
# mounted read-only at /data/barn in the bridge.
# Ports are published on 127.0.0.1 only: gRPC 50051-50053, metrics 9464-9466 (MIRAGE_GRPC_PORT_N
# and MIRAGE_METRICS_PORT_N change them).

name: mirage

x-server: &server
  image: localhost/mirage-server:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
    target: server
  restart: "no"
  # The image's HEALTHCHECK, spelled out: the standard gRPC health service, asked by the CLI.
  healthcheck:
    test: ["CMD", "mirage", "health", "-s", "127.0.0.1:50051", "--timeout", "2"]
    interval: 5s
    timeout: 3s
    retries: 3
    start_period: 5s
  # SIGTERM drains (drain_timeout_s 5 s); give it that long before SIGKILL.
  stop_grace_period: 10s
  read_only: true
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]

services:
  server-1:
    <<: *server
    ports:
      - "127.0.0.1:${MIRAGE_GRPC_PORT_1:-50051}:50051"
      - "127.0.0.1:${MIRAGE_METRICS_PORT_1:-9464}:9464"
  server-2:
    <<: *server
    ports:
      - "127.0.0.1:${MIRAGE_GRPC_PORT_2:-50052}:50051"
      - "127.0.0.1:${MIRAGE_METRICS_PORT_2:-9465}:9464"
  server-3:
    <<: *server
    ports:
      - "127.0.0.1:${MIRAGE_GRPC_PORT_3:-50053}:50051"
      - "127.0.0.1:${MIRAGE_METRICS_PORT_3:-9466}:9464"

  bridge:
    image: localhost/mirage-bridge:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: bridge
    depends_on:
      server-1: {condition: service_healthy}
      server-2: {condition: service_healthy}
      server-3: {condition: service_healthy}
    restart: "no"
    # Paced by the wall clock (--real-time), so a replica can fail during the drive; the bridge
    # exits 0 when the robot reached the goal, 3 on a collision or timeout.
    command:
      - --robot=sim
      - --world=${MIRAGE_WORLD:-1}
      - --policy=${MIRAGE_POLICY:-lfh-1.0}
      - --server=server-1:50051,server-2:50051,server-3:50051
      - --real-time
      - --trajectory=/out/bridge.csv
    volumes:
      - ${MIRAGE_BARN_DIR:-../data/barn}:/data/barn:ro
      - bridge-out:/out
    read_only: true
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]

volumes:
  bridge-out: {}
