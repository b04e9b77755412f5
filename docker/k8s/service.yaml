apiVersion: v1
kind: Service
metadata:
  name: signcast
  labels: { app.kubernetes.io/name: signcast }
spec:
  selector: { app.kubernetes.io/name: signcast }
  ports:
    - { name: http, port: 80, targetPort: http, protocol: TCP }
    # gRPC is HTTP/2: balance per request with an L7 proxy or mesh; a plain Service balances
    # per connection.
    - { name: grpc, port: 50051, targetPort: grpc, protocol: TCP, appProtocol: kubernetes.io/h2c }
