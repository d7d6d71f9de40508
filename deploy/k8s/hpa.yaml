# Scale on CPU: the server's work is planning, all on the CPU, and it keeps no state, so a new
# pod is useful as soon as it is ready. Existing HTTP/2 connections do not move to new pods by
# themselves: clients spread onto them as connections are recycled (max_connection_age_s) or
# re-resolve (headless Service).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: mirage-server
  labels:
    app.kubernetes.io/name: mirage-server
    app.kubernetes.io/part-of: mirage
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: mirage-server
  minReplicas: 3
  maxReplicas: 12
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 60
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
      policies:
        - type: Pods
          value: 1
          periodSeconds: 60
