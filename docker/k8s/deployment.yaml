# signcast replicas are stateless (avatars are read-only files, streams live in memory):
# scale horizontally behind the Service. Checked by reading (no cluster here).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: signcast
  labels: { app.kubernetes.io/name: signcast }
spec:
  replicas: 2
  selector:
    matchLabels: { app.kubernetes.io/name: signcast }
  strategy:
    type: RollingUpdate
    rollingUpdate: { maxUnavailable: 0, maxSurge: 1 }
  template:
    metadata:
      labels: { app.kubernetes.io/name: signcast }
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # More than SIGNCAST_SHUTDOWN_GRACE: streams get their grace period after SIGTERM.
      terminationGracePeriodSeconds: 20
      securityContext: { runAsNonRoot: true, runAsUser: 10001 }
      containers:
        - name: signcast
          image: signcast:latest
          args: ["serve"]
          ports:
            - { name: http, containerPort: 8080 }
            - { name: grpc, containerPort: 50051 }
          env:
            - { name: SIGNCAST_HTTP, value: "0.0.0.0:8080" }
            - { name: SIGNCAST_GRPC, value: "0.0.0.0:50051" }
            - { name: SIGNCAST_AVATARS, value: "/srv/signcast/avatars" }
            - { name: SIGNCAST_MAX_STREAMS, value: "2000" }
            - { name: SIGNCAST_SHUTDOWN_GRACE, value: "10" }
            - name: SIGNCAST_ADMIN_KEYS
              valueFrom:
                secretKeyRef: { name: signcast-admin, key: keys, optional: true }
          readinessProbe:
            httpGet: { path: /readyz, port: http }
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            httpGet: { path: /healthz, port: http }
            initialDelaySeconds: 5
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests: { cpu: "500m", memory: 256Mi }
            limits: { cpu: "2", memory: 1Gi }
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
          volumeMounts:
            - { name: xdg, mountPath: /tmp/xdg }
      volumes:
        - name: xdg
          emptyDir: {}
