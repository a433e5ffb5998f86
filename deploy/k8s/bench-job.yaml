# A benchmark as a Kubernetes Indexed Job: `completions` pods, each running the shard
# JOB_COMPLETION_INDEX / SHARDS (keep SHARDS equal to completions), writing its lines to the
# shared volume. Then run summarize-job.yaml:
#   kubectl apply -f deploy/k8s/bench-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/nfnav-bench
#   kubectl apply -f deploy/k8s/summarize-job.yaml
apiVersion: batch/v1
kind: Job
metadata:
  name: nfnav-bench
spec:
  completionMode: Indexed
  completions: 20
  parallelism: 10
  backoffLimitPerIndex: 2
  maxFailedIndexes: 5
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: bench
          image: nfnav:latest # built from deploy/Containerfile
          command: ["/opt/nfnav/deploy/k8s/shard.sh", "worlds/suites/barn.ron"]
          workingDir: /opt/nfnav
          env:
            - name: SHARDS
              value: "20"
            - name: JOBS
              value: "2"
          resources:
            requests: { cpu: "2", memory: 256Mi }
            limits: { memory: 512Mi }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: nfnav-results
