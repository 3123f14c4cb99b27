# Kubernetes manifests for samp-server. Apply: kubectl apply -f deploy/k8s/
# tests/deploy cross-checks ports, probe service names, image and user against
# the server's defaults (server/config.h) and the Dockerfile.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: samp-server
  labels:
    app.kubernetes.io/name: samp-server
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: samp-server
  template:
    metadata:
      labels:
        app.kubernetes.io/name: samp-server
    spec:
      # SIGTERM starts the drain (NOT_SERVING, then finish in-flight calls):
      # longer than --shutdown_notice_seconds + --shutdown_grace_seconds.
      terminationGracePeriodSeconds: 20
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: samp-server
          image: samp-server:0.1.0
          # On SIGTERM: NOT_SERVING for 5 s while still serving (probes and the
          # Service notice), then 10 s for calls in flight.
          args: ["--host=0.0.0.0", "--port=50051", "--shutdown_notice_seconds=5",
                 "--shutdown_grace_seconds=10"]
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          readinessProbe:
            grpc:
              port: 50051
              service: samp.v1.MotionService
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            grpc:
              port: 50051
              service: samp.v1.MotionService
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              memory: 6Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
---
apiVersion: v1
kind: Service
metadata:
  name: samp-server
  labels:
    app.kubernetes.io/name: samp-server
spec:
  selector:
    app.kubernetes.io/name: samp-server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
