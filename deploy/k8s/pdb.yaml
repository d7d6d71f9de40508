# Voluntary disruptions (node drains, upgrades) take down at most one replica at a time.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: mirage-server
  labels:
    app.kubernetes.io/name: mirage-server
    app.kubernetes.io/part-of: mirage
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: mirage-server
