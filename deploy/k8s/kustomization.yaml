# kubectl apply -k deploy/k8s     (kubectl >= 1.14; or apply the five files listed below)
# Set the image for your registry with an overlay or:
#   cd deploy/k8s && kustomize edit set image mirage-server=REGISTRY/mirage-server:TAG
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - configmap.yaml
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
