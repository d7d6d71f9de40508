# yamllint settings for docker/compose.yaml and deploy/k8s/ (tests/containers/lint_k8s.sh).
extends: default
rules:
  line-length: {max: 100}
  document-start: disable   # Kubernetes and compose files usually start without '---'
  comments: {min-spaces-from-content: 1}
  truthy: {check-keys: false}
