apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: signcast
spec:
  scaleTargetRef: { apiVersion: apps/v1, kind: Deployment, name: signcast }
  minReplicas: 2
  maxReplicas: 20
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: { type: Utilization, averageUtilization: 70 }
  behavior:
    # Streams are long-lived: scale down slowly so drained pods are not replaced at once.
    scaleDown:
      stabilizationWindowSeconds: 300
      policies: [{ type: Pods, value: 1, periodSeconds: 60 }]
