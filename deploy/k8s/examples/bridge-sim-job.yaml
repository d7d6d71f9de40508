# An example, not part of kustomization.yaml: the robot bridge driving the built-in simulated
# robot through BARN world 1 against the cluster's planners, as a one-off Job (a smoke test of
# a deployment). A real bridge runs next to its robot, outside the cluster, with --robot ros.
# The image is mirage-bridge with the BARN worlds baked in (docker/bridge-barn.Dockerfile, built
# from the repository's data/barn): the plain mirage-bridge image needs them mounted at
# /data/barn.
#   kubectl apply -f deploy/k8s/examples/bridge-sim-job.yaml
#   kubectl logs -f job/mirage-bridge-sim
apiVersion: batch/v1
kind: Job
metadata:
  name: mirage-bridge-sim
  labels:
    app.kubernetes.io/name: mirage-bridge
    app.kubernetes.io/part-of: mirage
spec:
  backoffLimit: 0
  ttlSecondsAfterFinished: 3600
  template:
    metadata:
      labels:
        app.kubernetes.io/name: mirage-bridge
        app.kubernetes.io/part-of: mirage
    spec:
      restartPolicy: Never
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: mirage-bridge
          image: mirage-bridge-barn:0.1.0
          imagePullPolicy: IfNotPresent
          # The headless Service resolves to every ready pod; the bridge's channel balances
          # over them per request (gRPC round_robin, servers.load_balancing) and drops a pod
          # that goes away. The ClusterIP Service (mirage-server:50051) would pin the robot to
          # one pod per connection (kube-proxy balances connections, not calls).
          args:
            - --robot=sim
            - --world=1
            - --policy=lfh-1.0
            - --server=dns:///mirage-server-headless:50051
            - --real-time
          resources:
            requests:
              cpu: 250m
              memory: 64Mi
            limits:
              cpu: "1"
              memory: 256Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
