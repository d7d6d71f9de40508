# Two Services over the same pods.
#
# mirage-server-headless: no cluster IP; DNS answers with every ready pod's address. For
#   clients that balance themselves (gRPC round_robin over dns:///mirage-server-headless:50051,
#   or a bridge given several --server addresses): each request can go to another pod, and a
#   draining pod drops out of DNS.
# mirage-server: a normal ClusterIP Service. kube-proxy balances at L4, per TCP connection; a
#   gRPC client keeps one HTTP/2 connection for hours, so each client sticks to one pod until
#   the connection ends (max_connection_age_s in configmap.yaml bounds that). Fine for many
#   robots; an L7 proxy (Envoy, a service mesh, a gRPC-aware ingress) balances per request.
apiVersion: v1
kind: Service
metadata:
  name: mirage-server-headless
  labels:
    app.kubernetes.io/name: mirage-server
    app.kubernetes.io/part-of: mirage
spec:
  clusterIP: None
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/name: mirage-server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: kubernetes.io/h2c
---
apiVersion: v1
kind: Service
metadata:
  name: mirage-server
  labels:
    app.kubernetes.io/name: mirage-server
    app.kubernetes.io/part-of: mirage
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: mirage-server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: kubernetes.io/h2c
    - name: metrics
      port: 9464
      targetPort: metrics
      protocol: TCP
      appProtocol: http
