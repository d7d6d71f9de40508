# mirage-server's configuration (mirage.config.v1.ServerConfig text-proto), mounted at
# /etc/mirage/server.textproto over the image's own. Only keys that differ from the defaults
# (config/server.textproto lists every key); unknown keys make the server exit with status 2.
# A change needs a rollout (kubectl rollout restart deployment/mirage-server): the server reads
# the file at start, and SIGHUP/`mirage reload` re-read only models_dir and planner.
apiVersion: v1
kind: ConfigMap
metadata:
  name: mirage-server-config
  labels:
    app.kubernetes.io/name: mirage-server
    app.kubernetes.io/part-of: mirage
data:
  server.textproto: |
    address: "0.0.0.0:50051"
    models_dir: "/usr/share/mirage/models"  # baked into the image

    keepalive {
      time_s: 30
      timeout_s: 10
      min_client_ping_interval_s: 5
      permit_without_calls: true
      # Recycle each connection after 5 min (GOAWAY, then 10 s for calls in flight): clients
      # re-resolve and reconnect, so replicas added by the autoscaler get their share of
      # long-lived robot connections. A PlanStream session is cut at the age and its bridge
      # moves it to another replica (at most one missed cycle); unary robots do not notice.
      max_connection_age_s: 300
      max_connection_age_grace_s: 10
    }

    metrics {
      address: "0.0.0.0:9464"  # Prometheus /metrics; /healthz
    }

    log {
      level: "info"
      format: FORMAT_JSON  # one JSON object per line, for the cluster's log shipper
    }

    drain_timeout_s: 5
