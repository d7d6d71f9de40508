# The planning server: stateless replicas (every request carries the planner state), so any pod
# can answer any request and the Deployment scales freely (hpa.yaml).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: mirage-server
  labels:
    app.kubernetes.io/name: mirage-server
    app.kubernetes.io/part-of: mirage
spec:
  replicas: 3
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: mirage-server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: mirage-server
        app.kubernetes.io/part-of: mirage
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      automountServiceAccountToken: false
      # SIGTERM: health NOT_SERVING at once, new calls refused, calls in flight get
      # drain_timeout_s (5 s). preStop first waits 5 s so that endpoints and client-side
      # resolvers drop the pod while it still answers.
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      # Spread replicas over machines, so that one node's loss takes at most its share.
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: mirage-server
      containers:
        - name: mirage-server
          # Built by docker/Dockerfile (target server) and pushed to your registry; the models
          # are baked in (/usr/share/mirage/models), so an image tag is a model version.
          image: mirage-server:0.1.0
          imagePullPolicy: IfNotPresent
          # command replaces the image's ENTRYPOINT, args its CMD. The ENTRYPOINT already
          # carries --config, so args alone would pass it twice, and the server exits at start
          # ("--config: At Most 1 required but received 2"): name the binary, then its flags.
          command: ["mirage-server"]
          args: ["--config", "/etc/mirage/server.textproto"]
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9464
              protocol: TCP
          # Native gRPC probes (Kubernetes >= 1.24, GA in 1.27) on grpc.health.v1.Health.
          # Readiness asks mirage.v1.Planner, which is NOT_SERVING while models reload and
          # during the drain, so traffic moves away; liveness asks the server ("").
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 1
            failureThreshold: 30
          readinessProbe:
            grpc:
              port: 50051
              service: mirage.v1.Planner
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "5"]
          # A plan costs about 0.35 ms of one core (lfh-1.0; hlsd-1.0 0.1 ms), so a 20 Hz robot
          # needs under 1% of a core; memory peaked at 33 MiB under load (BENCHMARKS.md).
          # The CPU limit is generous on purpose: CFS throttling stalls a pod for the rest of
          # its 100 ms period, longer than the bridge's 40 ms deadline.
          resources:
            requests:
              cpu: 500m
              memory: 128Mi
            limits:
              cpu: "2"
              memory: 512Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: config
              mountPath: /etc/mirage
              readOnly: true
      volumes:
        - name: config
          configMap:
            name: mirage-server-config
