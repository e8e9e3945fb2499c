#include "core/net/frame_cipher.h"

#include <openssl/evp.h>
#include <QCryptographicHash>
#include <QMessageAuthenticationCode>
#include <QtEndian>
#include <memory>

namespace roombots::net {

namespace {

QByteArray hmac(const QByteArray& key, const QByteArray& message) {
    return QMessageAuthenticationCode::hash(message, key, QCryptographicHash::Sha256);
}

// the 96-bit nonce of a frame: four zero bytes, then its sequence number (big-endian)
QByteArray nonceOf(quint64 sequence) {
    QByteArray nonce(12, '\0');
    qToBigEndian<quint64>(sequence, nonce.data() + 4);
    return nonce;
}

using Context = std::unique_ptr<EVP_CIPHER_CTX, decltype(&EVP_CIPHER_CTX_free)>;

const unsigned char* bytes(const QByteArray& b) {
    return reinterpret_cast<const unsigned char*>(b.constData());
}

}  // namespace

SessionKeys sessionKeys(const QByteArray& secret, const QByteArray& serverNonce,
                        const QByteArray& clientNonce, bool forServer) {
    const QByteArray master =
        hmac(secret, QByteArrayLiteral("roombots-session") + serverNonce + clientNonce);
    const QByteArray toClient = hmac(master, QByteArrayLiteral("server->client"));
    const QByteArray toServer = hmac(master, QByteArrayLiteral("client->server"));
    return forServer ? SessionKeys{toClient, toServer} : SessionKeys{toServer, toClient};
}

QByteArray FrameCipher::seal(const QByteArray& header, const QByteArray& payload) {
    Context ctx(EVP_CIPHER_CTX_new(), &EVP_CIPHER_CTX_free);
    QByteArray out(payload.size() + kSealTagBytes, Qt::Uninitialized);
    auto* o = reinterpret_cast<unsigned char*>(out.data());
    const QByteArray nonce = nonceOf(sendSequence_);
    int n = 0, m = 0;
    const bool ok = ctx &&
                    EVP_EncryptInit_ex(ctx.get(), EVP_chacha20_poly1305(), nullptr,
                                       bytes(keys_.send), bytes(nonce)) == 1 &&
                    EVP_EncryptUpdate(ctx.get(), nullptr, &n, bytes(header), header.size()) == 1 &&
                    EVP_EncryptUpdate(ctx.get(), o, &n, bytes(payload), payload.size()) == 1 &&
                    EVP_EncryptFinal_ex(ctx.get(), o + n, &m) == 1 &&
                    EVP_CIPHER_CTX_ctrl(ctx.get(), EVP_CTRL_AEAD_GET_TAG, kSealTagBytes,
                                        o + payload.size()) == 1;
    // (only a broken OpenSSL fails here; a frame that cannot be sealed is never sent clear)
    if (!ok)
        qFatal("ChaCha20-Poly1305 sealing failed");
    ++sendSequence_;
    return out;
}

std::optional<QByteArray> FrameCipher::open(const QByteArray& header, const QByteArray& sealed,
                                            QString* why) {
    if (sealed.size() < kSealTagBytes) {
        if (why)
            *why = QStringLiteral("sealed frame shorter than its tag");
        return std::nullopt;
    }
    const int length = sealed.size() - kSealTagBytes;
    Context ctx(EVP_CIPHER_CTX_new(), &EVP_CIPHER_CTX_free);
    QByteArray out(length, Qt::Uninitialized);
    auto* o = reinterpret_cast<unsigned char*>(out.data());
    QByteArray tag = sealed.right(kSealTagBytes);
    const QByteArray nonce = nonceOf(receiveSequence_);
    int n = 0, m = 0;
    const bool ok =
        ctx &&
        EVP_DecryptInit_ex(ctx.get(), EVP_chacha20_poly1305(), nullptr, bytes(keys_.receive),
                           bytes(nonce)) == 1 &&
        EVP_DecryptUpdate(ctx.get(), nullptr, &n, bytes(header), header.size()) == 1 &&
        EVP_DecryptUpdate(ctx.get(), o, &n, bytes(sealed), length) == 1 &&
        EVP_CIPHER_CTX_ctrl(ctx.get(), EVP_CTRL_AEAD_SET_TAG, kSealTagBytes, tag.data()) == 1 &&
        EVP_DecryptFinal_ex(ctx.get(), o + n, &m) == 1;
    if (!ok) {
        if (why)
            *why = QStringLiteral(
                       "frame %1 failed authentication (tampered with, replayed, out "
                       "of order, after a lost frame, or another key)")
                       .arg(receiveSequence_);
        return std::nullopt;
    }
    ++receiveSequence_;
    return out;
}

}  // namespace roombots::net
