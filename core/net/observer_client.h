#pragma once
// A client that watches a server's run (report 2.3; the GUI's live view): it connects as an
// observer, proves the shared secret, and receives every log row of the run (the earlier ones
// first), then the end of the run. It evaluates nothing.

#include "core/net/connection.h"

#include <QObject>
#include <QTimer>
#include <vector>

namespace roombots::net {

/// Settings of an ObserverClient. Times in milliseconds.
struct ObserverSettings {
    /// Server address (name or IP) and port.
    QString host = QStringLiteral("127.0.0.1");
    quint16 port = 0;
    /// The shared secret (empty when the server has none).
    QByteArray secret;
    /// Name in the server's logs; empty means defaultClientName().
    QString name;
    /// Largest frame accepted from the server [bytes].
    qint64 maxFrameBytes = kDefaultMaxFrameBytes;
    /// The server is taken for lost after this long without a frame (it sends heartbeats).
    int peerTimeoutMs = 30000;
};

/// Watches the progress of a server's run. Use it from the thread that created it.
class ObserverClient : public QObject {
    Q_OBJECT
public:
    /// An observer of the server of settings; call connectToServer() to start.
    explicit ObserverClient(ObserverSettings settings, QObject* parent = nullptr);
    ~ObserverClient() override;

    /// Connects and authenticates (asynchronously: see connected() and failed()).
    void connectToServer();
    /// Closes the connection (no signal).
    void disconnectFromServer();

    /// True while connected and authenticated.
    bool isConnected() const { return welcomed_ && connection_; }
    /// Every row received so far, in order.
    const std::vector<optim::LogRow>& rows() const { return rows_; }
    /// The run's config bytes as the server sent them (empty before connected()).
    const QByteArray& config() const { return config_; }
    /// How long the run goes, as the server last said (no limits before it did).
    const RunLimits& limits() const { return limits_; }

Q_SIGNALS:
    /// Authenticated; rows follow.
    void connected();
    /// One log row of the run (an iteration completed).
    void rowReceived(const roombots::optim::LogRow& row);
    /// The run is over; the server closes the connection.
    void runFinished(const roombots::net::RunSummary& summary);
    /// The connection ended before the run did (refused, bad server proof, lost): why.
    void failed(const QString& message);

private:
    void onMessage(const Message& m);
    void onClosed(const QString& reason);
    void drop();

    ObserverSettings settings_;
    Connection* connection_ = nullptr;
    QByteArray serverNonce_, clientNonce_;
    QByteArray config_;
    RunLimits limits_;
    std::vector<optim::LogRow> rows_;
    QTimer watchdog_;
    bool welcomed_ = false;
    bool over_ = false;
};

}  // namespace roombots::net
