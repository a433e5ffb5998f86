# The summary of a finished nfnav-bench Job's shards (see bench-job.yaml).
apiVersion: batch/v1
kind: Job
metadata:
  name: nfnav-summary
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: summarize
          image: nfnav:latest
          command: ["/opt/nfnav/deploy/k8s/summarize.sh"]
          workingDir: /opt/nfnav
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: nfnav-results
