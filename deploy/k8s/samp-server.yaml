# Kubernetes manifests for samp-server. Apply: kubectl apply -f deploy/k8s/
# tests/deploy cross-checks ports, probe service names, image, user and the
# TLS and tenants files against the server's defaults (server/config.h) and
# the Dockerfile.
#
# The server speaks TLS only and admits only tenants' tokens. It needs two
# Secrets first (docs/reliability.md, "Tenants and TLS"):
#   kubectl create secret generic samp-server-tls --from-file=tls.crt \
#     --from-file=tls.key --from-file=ca.crt   # a certificate for "samp-server"
#   kubectl create secret generic samp-server-tenants --from-file=tenants
# where tenants holds one "<name> <token>" line per tenant.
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
          image: samp-server:0.2.0
          # On SIGTERM: NOT_SERVING for 5 s while still serving (probes and the
          # Service notice), then 10 s for calls in flight.
          args: ["--host=0.0.0.0", "--port=50051", "--shutdown_notice_seconds=5",
                 "--shutdown_grace_seconds=10",
                 "--tls_cert_file=/etc/samp/tls/tls.crt", "--tls_key_file=/etc/samp/tls/tls.key",
                 "--tenants_file=/etc/samp/tenants/tenants",
                 "--scene_store_mb=2048"]
          volumeMounts:
            - name: tls
              mountPath: /etc/samp/tls
              readOnly: true
            - name: tenants
              mountPath: /etc/samp/tenants
              readOnly: true
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          # Kubernetes' own gRPC probe speaks no TLS: the probe binary runs in
          # the container, over TLS to the loopback address, trusting ca.crt
          # and checking the certificate's name. The health service needs no
          # token.
          readinessProbe:
            exec:
              command: ["/usr/local/bin/samp-healthcheck", "--address=127.0.0.1:50051",
                        "--service=samp.v1.MotionService", "--tls_ca_file=/etc/samp/tls/ca.crt",
                        "--tls_server_name=samp-server"]
            timeoutSeconds: 3
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            exec:
              command: ["/usr/local/bin/samp-healthcheck", "--address=127.0.0.1:50051",
                        "--service=samp.v1.MotionService", "--tls_ca_file=/etc/samp/tls/ca.crt",
                        "--tls_server_name=samp-server"]
            timeoutSeconds: 3
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            # The store (2 GiB) plus two of the worst builds the limits allow
            # at once (--worker_threads 2, about 2.75 GiB each) and the
            # server itself (about 0.3 GiB): 7.8 GiB (docs/reliability.md).
            limits:
              memory: 8Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
      volumes:
        - name: tls
          secret:
            secretName: samp-server-tls
            defaultMode: 0440  # readable by fsGroup (the server's group)
        - name: tenants
          secret:
            secretName: samp-server-tenants
            defaultMode: 0440  # readable by fsGroup (the server's group)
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
